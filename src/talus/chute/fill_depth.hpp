#pragma once
// The fill fraction reached (PHYSICS.md section 4): the settled depth of the material at the
// gate, along n from the lowest point of the cross-section, over the section's depth.
// The depth is read in a slab of two large diameters against the gate: across t, in cells
// one large diameter wide, the highest grain top of each cell marks the surface, and the
// depth is the mean over the cells that hold grains.

#include "talus/geometry/chute.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::chute {

double fill_depth_at_gate(const state::ParticleStore& p, const geometry::Chute& chute);

// A periodic chute's bed depth: the mean, over cells one large diameter square in (s, t) that
// hold grains, of the highest grain top above the section's lowest point.
double bed_surface_height(const state::ParticleStore& p, const geometry::Chute& chute);

inline double fill_fraction_at_gate(const state::ParticleStore& p, const geometry::Chute& chute) {
  return fill_depth_at_gate(p, chute) / chute.spec().section->depth();
}

}  // namespace talus::chute
