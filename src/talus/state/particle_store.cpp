#include "talus/state/particle_store.hpp"

#include "talus/core/constants.hpp"

namespace talus::state {

std::uint32_t ParticleStore::add(const ParticleInit& p, double density) {
  const double m = core::sphere_mass(p.radius, density);
  fixed_count_ += p.fixed;
  id.push_back(next_id_);
  species.push_back(p.species);
  material.push_back(p.material);
  radius.push_back(p.radius);
  mass.push_back(m);
  inv_mass.push_back(p.fixed ? 0.0 : 1.0 / m);
  inv_inertia.push_back(p.fixed ? 0.0 : 1.0 / core::sphere_inertia(m, p.radius));
  x.push_back(p.position);
  v.push_back(p.fixed ? Vec3{} : p.velocity);
  w.push_back(p.fixed ? Vec3{} : p.angular_velocity);
  f.push_back({});
  t.push_back({});
  return next_id_++;
}

namespace {
template <class T>
void compact(std::vector<T>& a, const std::vector<char>& flag) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!flag[i]) a[out++] = a[i];
  }
  a.resize(out);
}
}  // namespace

void ParticleStore::remove_flagged(const std::vector<char>& flag) {
  for (std::size_t i = 0; i < flag.size(); ++i) fixed_count_ -= flag[i] && is_fixed(i);
  compact(id, flag);
  compact(species, flag);
  compact(material, flag);
  compact(radius, flag);
  compact(mass, flag);
  compact(inv_mass, flag);
  compact(inv_inertia, flag);
  compact(x, flag);
  compact(v, flag);
  compact(w, flag);
  compact(f, flag);
  compact(t, flag);
}

}  // namespace talus::state
