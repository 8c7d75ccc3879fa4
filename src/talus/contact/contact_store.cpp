#include "talus/contact/contact_store.hpp"

namespace talus::contact {

void ContactStore::save_pairs(const neighbor::VerletList& list, std::span<const std::uint32_t> id,
                              PairRuns contacts) {
  if (pairs_saved_) return;
  saved_pairs_.save(list, id, pair_xi_, contacts);
  pairs_saved_ = true;
}

void ContactStore::save_walls(const neighbor::WallCandidates& cand) {
  if (walls_saved_) return;
  saved_walls_.save(cand.key, wall_xi_);
  walls_saved_ = true;
}

std::size_t ContactStore::restore_pairs(const state::ParticleStore& p,
                                        const neighbor::VerletList& list) {
  pair_xi_.resize(list.pair_count());
  pairs_saved_ = false;
  return saved_pairs_.restore(p, list, pair_xi_);
}

std::size_t ContactStore::restore_walls(const state::ParticleStore& p,
                                        const neighbor::WallCandidates& cand) {
  wall_xi_.resize(cand.size());
  walls_saved_ = false;
  return saved_walls_.restore(p, cand.particle, cand.key, wall_xi_);
}

namespace {

void put_springs(core::ArchiveWriter& out, const std::vector<SavedSpring>& springs) {
  std::vector<std::uint64_t> keys(springs.size());
  std::vector<Vec3> xi(springs.size());
  for (std::size_t s = 0; s < springs.size(); ++s) {
    keys[s] = springs[s].key;
    xi[s] = springs[s].xi;
  }
  out.put_vector(keys);
  out.put_vector(xi);
}

std::vector<SavedSpring> get_springs(core::ArchiveReader& in) {
  const auto keys = in.get_vector<std::uint64_t>();
  const auto xi = in.get_vector<Vec3>();
  if (keys.size() != xi.size()) throw core::ArchiveError("contact arrays of different lengths");
  std::vector<SavedSpring> springs(keys.size());
  for (std::size_t s = 0; s < springs.size(); ++s) springs[s] = {keys[s], xi[s]};
  return springs;
}

}  // namespace

void ContactStore::springs(const neighbor::VerletList& list, std::span<const std::uint32_t> id,
                           PairRuns contacts, const neighbor::WallCandidates& cand,
                           std::vector<SavedSpring>& pairs, std::vector<SavedSpring>& walls) const {
  if (pairs_saved_)
    pairs = saved_pairs_.entries();
  else
    collect_pair_springs(list, id, pair_xi_, pairs, contacts);
  if (walls_saved_)
    walls = saved_walls_.entries();
  else
    collect_springs(cand.key, wall_xi_, walls);
}

void ContactStore::write(core::ArchiveWriter& out, const std::vector<SavedSpring>& pairs,
                         const std::vector<SavedSpring>& walls) {
  out.section("contact-history");
  put_springs(out, pairs);
  put_springs(out, walls);
}

void ContactStore::save(core::ArchiveWriter& out, const neighbor::VerletList& list,
                        std::span<const std::uint32_t> id, PairRuns contacts,
                        const neighbor::WallCandidates& cand) const {
  std::vector<SavedSpring> pairs, walls;
  springs(list, id, contacts, cand, pairs, walls);
  write(out, pairs, walls);
}

void ContactStore::restore(core::ArchiveReader& in) {
  in.expect_section("contact-history");
  saved_pairs_.set_entries(get_springs(in));
  saved_walls_.set_entries(get_springs(in));
  pairs_saved_ = walls_saved_ = true;
  pair_xi_.clear();
  wall_xi_.clear();
}

}  // namespace talus::contact
