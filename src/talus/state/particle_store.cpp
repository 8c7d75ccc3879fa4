#include "talus/state/particle_store.hpp"

#include <algorithm>
#include <type_traits>

#include "talus/core/constants.hpp"
#include "talus/core/parallel.hpp"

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
template <class T>
void gather(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(a.size());
  core::for_each_index(a.size(), core::worth_a_team(a.size(), 4096),
                       [&](std::size_t s) { tmp[s] = a[order[s]]; });
  a.swap(tmp);
}
}  // namespace

template <class Self, class F>
void ParticleStore::each_array(Self& self, F&& visit) {
  visit(self.id);
  visit(self.species);
  visit(self.material);
  visit(self.radius);
  visit(self.mass);
  visit(self.inv_mass);
  visit(self.inv_inertia);
  visit(self.x);
  visit(self.v);
  visit(self.w);
  visit(self.f);
  visit(self.t);
}

void ParticleStore::pack(std::size_t i, core::Bytes& out) const {
  each_array(*this, [&](const auto& a) { core::append_bytes(out, a[i]); });
}

void ParticleStore::append_packed(core::ByteReader& in) {
  each_array(*this, [&](auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    a.push_back(in.get<T>());
  });
  fixed_count_ += is_fixed(size() - 1);
  next_id_ = std::max(next_id_, id.back() + 1);
}

void ParticleStore::truncate(std::size_t n) {
  for (std::size_t i = n; i < size(); ++i) fixed_count_ -= is_fixed(i);
  each_array(*this, [&](auto& a) { a.resize(n); });
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  each_array(*this, [&](auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if constexpr (std::is_same_v<T, std::uint32_t>) gather(a, order, scratch_.u32);
    if constexpr (std::is_same_v<T, std::uint16_t>) gather(a, order, scratch_.u16);
    if constexpr (std::is_same_v<T, double>) gather(a, order, scratch_.f64);
    if constexpr (std::is_same_v<T, Vec3>) gather(a, order, scratch_.vec);
  });
}

void ParticleStore::remove_flagged(const std::vector<char>& flag) {
  for (std::size_t i = 0; i < flag.size(); ++i) fixed_count_ -= flag[i] && is_fixed(i);
  each_array(*this, [&](auto& a) { compact(a, flag); });
}

std::vector<std::uint32_t> ParticleStore::slots_after_removal(const std::vector<char>& flag) {
  std::vector<std::uint32_t> slot(flag.size());
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < flag.size(); ++i) slot[i] = flag[i] ? kRemoved : next++;
  return slot;
}

void ParticleStore::save(core::ArchiveWriter& out) const {
  out.section("particles");
  out.put(next_id_);
  out.put_vector(id);
  out.put_vector(species);
  out.put_vector(material);
  out.put_vector(radius);
  out.put_vector(mass);
  out.put_vector(inv_mass);
  out.put_vector(inv_inertia);
  out.put_vector(x);
  out.put_vector(v);
  out.put_vector(w);
  out.put_vector(f);
  out.put_vector(t);
}

void ParticleStore::restore(core::ArchiveReader& in) {
  in.expect_section("particles");
  in.get(next_id_);
  in.get_vector(id);
  in.get_vector(species);
  in.get_vector(material);
  in.get_vector(radius);
  in.get_vector(mass);
  in.get_vector(inv_mass);
  in.get_vector(inv_inertia);
  in.get_vector(x);
  in.get_vector(v);
  in.get_vector(w);
  in.get_vector(f);
  in.get_vector(t);
  const std::size_t n = id.size();
  for (std::size_t s :
       {species.size(), material.size(), radius.size(), mass.size(), inv_mass.size(),
        inv_inertia.size(), x.size(), v.size(), w.size(), f.size(), t.size()}) {
    if (s != n) throw core::ArchiveError("particle arrays of different lengths");
  }
  fixed_count_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    fixed_count_ += is_fixed(i);
    if (id[i] >= next_id_) throw core::ArchiveError("a particle id beyond the next id");
  }
}

std::vector<std::uint32_t> slots_by_id(const ParticleStore& p) {
  std::vector<std::uint32_t> order(p.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  return order;
}

void SlotIndex::build(const ParticleStore& p) {
  std::uint32_t max_id = 0;
  for (std::uint32_t id : p.id) max_id = std::max(max_id, id);
  dense_ = max_id < 8 * p.size() + 65536;
  if (dense_) {
    by_id_.assign(p.size() == 0 ? 0 : static_cast<std::size_t>(max_id) + 1, kNone);
    for (std::size_t s = 0; s < p.size(); ++s) by_id_[p.id[s]] = static_cast<std::uint32_t>(s);
  } else {
    sorted_.resize(p.size());
    for (std::size_t s = 0; s < p.size(); ++s)
      sorted_[s] = {p.id[s], static_cast<std::uint32_t>(s)};
    std::sort(sorted_.begin(), sorted_.end());
  }
}

}  // namespace talus::state
