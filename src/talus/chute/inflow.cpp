#include "talus/chute/inflow.hpp"

#include <algorithm>

namespace talus::chute {

insert::InsertSpec inflow_insertion(const geometry::Chute& chute, const InflowSpec& inflow) {
  insert::InsertSpec spec;
  spec.key = "inflow";
  spec.amount = insert::InsertSpec::Amount::kRate;
  spec.target = inflow.rate;
  spec.start = 0.0;
  spec.stop = inflow.duration;
  spec.interval = 0.002;
  spec.seed = inflow.seed;
  // Few tries a bead: a full inlet is the common case, and its beads wait for the next batch.
  spec.max_tries = 200;
  double d_max = 0.0;
  for (const insert::MixSpecies& m : inflow.mix) {
    d_max = std::max(d_max, m.diameter);
    insert::InsertSpecies s;
    s.species = m.species;
    s.material = m.material;
    s.density = m.density;
    s.fraction = m.fraction;
    s.sizes = m.sizes ? *m.sizes : insert::SizeDistribution::single(m.diameter);
    spec.species.push_back(std::move(s));
  }
  const geometry::ChuteSpec& c = chute.spec();
  const double depth = c.section->depth(), half = 2.0 * d_max;
  spec.region =
      insert::Shape::chute_section(c.section, c.base, std::max(0.0, inflow.position - half),
                                   std::min(c.length, inflow.position + half), depth / 3.0, depth);
  return spec;
}

}  // namespace talus::chute
