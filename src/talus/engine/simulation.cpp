#include "talus/engine/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "talus/core/error.hpp"
#include "talus/core/parallel.hpp"
#include "talus/integrate/velocity_verlet.hpp"

namespace talus::engine {

namespace {

// Particles gathered from the ranks of a split run, in id order (state::slots_by_id).
void sort_by_id(state::ParticleStore& p) { p.permute(state::slots_by_id(p)); }

}  // namespace

Simulation::Simulation(contact::PairTable table, std::vector<geometry::Wall> walls,
                       Settings settings)
    : table_(std::move(table)),
      walls_(std::move(walls)),
      wall_active_(walls_.size(), 1),
      settings_(settings),
      list_box_(settings.box),
      shifts_(settings.box.shifts()) {
  if (walls_.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("more than 65535 walls");
  neighbor::WallCandidates::first_primitive(walls_);  // throws if the keys cannot name them all
}

std::uint32_t Simulation::add_particle(const state::ParticleInit& p) {
  if (domain_) throw std::logic_error("a particle added alone to a simulation split over ranks");
  topology_changed_ = true;
  return particles_.add(p, table_.materials()[p.material].density);
}

void Simulation::add_particles(std::span<const state::ParticleInit> ps) {
  if (!domain_) {
    for (const state::ParticleInit& p : ps) add_particle(p);
    return;
  }
  // The new particles go after the rank's own, where its ghosts are: the springs are saved by
  // key while the lists still name their particles, and the ghosts are dropped, to be made
  // again (with the new particles') at the next step's rebuild.
  history_.save_pairs(list_, particles_.id, pair_buffer_.contacts);
  history_.save_walls(wall_cand_);
  pair_buffer_.contacts.clear();
  wall_buffer_.have_contacts = false;
  particles_.truncate(owned_);
  ghosts_dropped_ = true;
  for (const state::ParticleInit& p : ps) {
    if (domain_->owns(p.position)) {
      particles_.add(p, table_.materials()[p.material].density);
      ++owned_;
      if (!p.fixed) ++owned_mobile_;
    } else {
      particles_.reserve_ids(particles_.next_id() + 1);  // the id its owner gives it
    }
  }
  topology_changed_ = true;
}

const std::vector<std::uint32_t>& Simulation::remove_particles(const std::vector<char>& flag) {
  slot_after_ = state::ParticleStore::slots_after_removal(flag);
  if (domain_) {
    // A rank removes its own particles only; their ghosts elsewhere are parked until the
    // next rebuild (Domain::remove_owned).
    for (std::size_t i = owned_; i < flag.size(); ++i) {
      if (flag[i]) throw std::logic_error("a ghost removed from a simulation split over ranks");
    }
    std::size_t removed = 0, mobile = 0;
    for (std::size_t i = 0; i < owned_; ++i) {
      removed += flag[i] != 0;
      mobile += flag[i] && !particles_.is_fixed(i);
    }
    owned_ -= removed;
    owned_mobile_ -= mobile;
    domain_->remove_owned(particles_, slot_after_, owned_);
  }
  if (!prepared_ || topology_changed_) {
    // The lists are rebuilt at the next step anyway; springs are keyed by id, so saving
    // before the removal (while the list's slots still name the particles) and rebuilding
    // after it keeps every surviving contact. After a pair pass on the list as it is, only its
    // contacts can have a spring: those are looked at, not every listed pair.
    history_.save_pairs(list_, particles_.id, pair_buffer_.contacts);
    pair_buffer_.contacts.clear();  // they name slots that are going
    wall_buffer_.have_contacts = false;
    particles_.remove_flagged(flag);
    topology_changed_ = true;
    return slot_after_;
  }
  particles_.remove_flagged(flag);
  // The lists, less the removed particles, are still good for the others: no rebuild (a
  // chute's beads leave at the exit at thousands of steps, and each removal would otherwise
  // cost a rebuild of the lists). Springs follow their pairs; so do the near pairs and the
  // wall candidates' clearances, which hold as they did, since nothing moved: finding the
  // near pairs again and looking at every wall candidate after each removal would be work for
  // nothing.
  list_.remove_particles(slot_after_, kept_);
  history_.keep_pairs(kept_);
  pair_buffer_.remove(kept_, slot_after_);
  wall_cand_.remove_particles(slot_after_, kept_);
  history_.keep_walls(kept_);
  wall_buffer_.remove(kept_, slot_after_);
  return slot_after_;
}

void Simulation::deactivate_wall(std::size_t w) {
  if (!wall_active_[w]) return;
  wall_active_[w] = 0;
  topology_changed_ = true;
}

void Simulation::split_over(core::Comm& comm, std::optional<int> along) {
  // Before the first step, or after a restore (its lists are built again: see below).
  if (domain_) throw std::logic_error("a simulation split twice");
  if (comm.size() < 2) return;
  // The axis of the largest extent, where slabs are thickest for their ghosts.
  int axis = along.value_or(0);
  double longest = -1.0;
  for (int a = 0; a < 3 && !along; ++a) {
    double extent = settings_.box.length(a);
    if (!settings_.box.periodic[static_cast<std::size_t>(a)]) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec3& x : particles_.x) {
        lo = std::min(lo, x[a]);
        hi = std::max(hi, x[a]);
      }
      extent = hi - lo;
    }
    if (extent > longest) {
      longest = extent;
      axis = a;
    }
  }
  domain_ = std::make_unique<Domain>(comm, axis, settings_.box,
                                     neighbor::VerletList::cutoff(particles_, settings_.skin));
  list_box_ = domain_->list_box(settings_.box);
  shifts_ = list_box_.shifts();
  if (prepared_) {
    // A restored state's springs, saved by key while its lists still name their particles.
    history_.save_pairs(list_, particles_.id, pair_buffer_.contacts);
    history_.save_walls(wall_cand_);
    pair_buffer_.contacts.clear();
    wall_buffer_.have_contacts = false;
  }
  // Every rank holds every particle: the shares, and each rank's own, need no messages.
  domain_->balance(particles_, particles_.size());
  domain_->keep_own(particles_);
  owned_ = particles_.size();
  owned_mobile_ = particles_.mobile_count();
  topology_changed_ = true;
}

void Simulation::rebuild_neighbors() {
  history_.save_pairs(list_, particles_.id, pair_buffer_.contacts);
  history_.save_walls(wall_cand_);
  if (domain_) particles_.truncate(owned_);  // the ghosts: made again below
  if (settings_.box.any()) {
    // On the threads' halves, as the kick leaves the positions in their cores' caches.
    core::in_blocks(particles_.size(),
                    core::team_for(particles_.size(), neighbor::kParallelBuildMin),
                    [&](std::size_t, std::size_t lo, std::size_t hi) {
                      for (std::size_t i = lo; i < hi; ++i)
                        particles_.x[i] = settings_.box.wrap(particles_.x[i]);
                    });
  }
  if (domain_) {
    // The cut-off of every rank's particles (an insertion may have brought larger ones), before
    // the cuts move for it.
    double width = neighbor::VerletList::cutoff(particles_, settings_.skin);
    domain_->comm().max({&width, 1});
    domain_->widen_ghosts(width);
    // The cuts follow the flow every few rebuilds; then whoever left a slab moves, with its
    // springs, and the ghosts are made.
    if (list_.builds() % kBalanceEvery == 0) domain_->balance(particles_, particles_.size());
    domain_->migrate(particles_, history_.saved_pair_springs(), history_.saved_wall_springs());
  }
  if (settings_.reorder_every > 0 && list_.builds() % settings_.reorder_every == 0)
    reorder_particles();
  if (domain_) {
    owned_ = particles_.size();
    owned_mobile_ = particles_.mobile_count();
    domain_->make_ghosts(particles_);
    ghosts_dropped_ = false;
  }
  build_pair_list();
  find_wall_candidates();
  history_.restore_pairs(particles_, list_);
  history_.restore_walls(particles_, wall_cand_);
  topology_changed_ = false;
}

void Simulation::reorder_particles() {
  // The pair and wall loops fetch each partner's state by slot; in cell order a particle's
  // partners lie within a few cell layers of it in memory instead of anywhere. Springs are
  // keyed by id, so they follow (rebuild_neighbors saves them before and restores after).
  order_grid_.build(particles_, neighbor::VerletList::cutoff(particles_, settings_.skin),
                    list_box_);
  particles_.permute(order_grid_.items());
}

void Simulation::build_pair_list() {
  list_.build(particles_, settings_.skin, list_box_, owned_count());
  pair_buffer_.reset(list_.pair_count(), kNearSkinFraction * settings_.skin);
}

void Simulation::find_wall_candidates() {
  wall_cand_.build(particles_, owned_count(), walls_, wall_active_, settings_.skin, wall_time_);
  wall_buffer_.reset(wall_cand_.size());
}

void Simulation::rebuild_wall_candidates() {
  history_.save_walls(wall_cand_);
  find_wall_candidates();
  history_.restore_walls(particles_, wall_cand_);
}

void Simulation::save(core::ArchiveWriter& out) const {
  if (domain_) {
    save_split(out);
    return;
  }
  out.section("simulation");
  out.put(step_);
  out.put(time_);
  out.put(settings_.time_step);
  out.put(static_cast<std::uint8_t>(prepared_));
  out.put(static_cast<std::uint8_t>(topology_changed_));
  out.put(static_cast<std::uint8_t>(kicks_behind_));
  out.put(static_cast<std::uint64_t>(contacts_));
  out.put(max_overlap_ratio_);
  out.put(times_);
  out.put(static_cast<std::uint64_t>(list_.builds()));
  out.put_vector(wall_active_);
  particles_.save(out);
  out.section("contacts");
  out.put_vector(list_.positions_at_build());
  out.put(list_.drift_bound());
  out.put(list_.common_drift());
  out.put(drift_centre_);
  out.put_vector(wall_cand_.at_build);
  out.put(wall_cand_.time);
  out.put(static_cast<std::uint64_t>(wall_cand_.builds));
  // What the lists must rebuild to (checked on restoring), and the springs by key.
  out.put(static_cast<std::uint64_t>(list_.pair_count()));
  out.put_vector(wall_cand_.key);
  history_.save(out, list_, particles_.id, pair_buffer_.contacts, wall_cand_);
}

void Simulation::save_split(core::ArchiveWriter& out) const {
  // Each rank's own particles, and the springs it is the one to keep: those of its own
  // particles' walls, and of its pairs whose lower id is its own (the other rank of a pair
  // across a cut holds the same spring).
  std::vector<contact::SavedSpring> pairs, walls;
  history_.springs(list_, particles_.id, pair_buffer_.contacts, wall_cand_, pairs, walls);
  std::unordered_set<std::uint32_t> own(
      particles_.id.begin(), particles_.id.begin() + static_cast<std::ptrdiff_t>(owned_));
  std::erase_if(pairs, [&](const contact::SavedSpring& s) {
    return !own.contains(std::min(static_cast<std::uint32_t>(s.key >> 32),
                                  static_cast<std::uint32_t>(s.key & 0xffffffffu)));
  });
  std::erase_if(walls, [&](const contact::SavedSpring& s) {
    return !own.contains(static_cast<std::uint32_t>(s.key & 0xffffffffu));
  });
  core::Bytes mine;
  core::append_bytes(mine, particles_.next_id());
  core::append_bytes(mine, static_cast<std::uint64_t>(owned_));
  for (std::size_t i = 0; i < owned_; ++i) particles_.pack(i, mine);
  core::append_vector(mine, pairs);
  core::append_vector(mine, walls);
  double figures[2] = {static_cast<double>(own_contact_count()), 0.0};
  sum_over_ranks({figures, 1});
  figures[1] = max_overlap_ratio_;
  max_over_ranks({figures + 1, 1});
  const std::vector<core::Bytes> by_rank = domain_->comm().gather(mine, 0);
  if (domain_->rank() != 0) return;
  state::ParticleStore all;
  pairs.clear();
  walls.clear();
  for (const core::Bytes& b : by_rank) {
    core::ByteReader in(b);
    all.reserve_ids(in.get<std::uint32_t>());
    const auto n = in.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) all.append_packed(in);
    in.append_to(pairs);
    in.append_to(walls);
  }
  sort_by_id(all);
  const auto by_key = [](const contact::SavedSpring& a, const contact::SavedSpring& b) {
    return a.key < b.key;
  };
  std::sort(pairs.begin(), pairs.end(), by_key);
  std::sort(walls.begin(), walls.end(), by_key);
  // As one process saves a state whose lists are to be built again (after a removal): a run on
  // any number of ranks restores it and builds its lists at its next step.
  out.section("simulation");
  out.put(step_);
  out.put(time_);
  out.put(settings_.time_step);
  out.put(static_cast<std::uint8_t>(prepared_));
  out.put(std::uint8_t{1});  // topology changed: the lists are built again
  out.put(static_cast<std::uint8_t>(kicks_behind_));
  out.put(static_cast<std::uint64_t>(figures[0]));
  out.put(figures[1]);
  out.put(times_);
  out.put(static_cast<std::uint64_t>(list_.builds()));
  out.put_vector(wall_active_);
  all.save(out);
  out.section("contacts");
  out.put_vector(std::vector<Vec3>{});
  out.put(list_.drift_bound());
  out.put(list_.common_drift());
  out.put(drift_centre_);
  out.put_vector(std::vector<Vec3>{});
  out.put(wall_cand_.time);
  out.put(static_cast<std::uint64_t>(wall_cand_.builds));
  out.put(std::uint64_t{0});
  out.put_vector(std::vector<std::uint64_t>{});
  contact::ContactStore::write(out, pairs, walls);
}

void Simulation::restore(core::ArchiveReader& in) {
  in.expect_section("simulation");
  in.get(step_);
  in.get(time_);
  if (in.get<double>() != settings_.time_step)
    throw core::ArchiveError("saved with a different time step");
  prepared_ = in.get<std::uint8_t>() != 0;
  topology_changed_ = in.get<std::uint8_t>() != 0;
  kicks_behind_ = in.get<std::uint8_t>() != 0;
  contacts_ = in.get<std::uint64_t>();
  in.get(max_overlap_ratio_);
  in.get(times_);
  const auto builds = in.get<std::uint64_t>();
  in.get_vector(wall_active_);
  if (wall_active_.size() != walls_.size())
    throw core::ArchiveError("saved with a different number of walls");
  particles_.restore(in);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.material[i] >= table_.materials().size())
      throw core::ArchiveError("a particle of a material the case does not have");
  }
  in.expect_section("contacts");
  auto x_ref = in.get_vector<Vec3>();
  const auto list_drift = in.get<double>();
  const auto common_drift = in.get<Vec3>();
  in.get(drift_centre_);
  auto wall_ref = in.get_vector<Vec3>();
  const auto wall_ref_time = in.get<double>();
  const auto wall_builds = in.get<std::uint64_t>();
  const auto pair_count = in.get<std::uint64_t>();
  const auto cand_key = in.get_vector<std::uint64_t>();
  history_.restore(in);
  if (prepared_ && !topology_changed_) {
    // The lists as they were: each built from the positions it was built from, with the pair
    // list's drift as it was (its next tests depend on it).
    if (x_ref.size() != particles_.size() || wall_ref.size() != particles_.size())
      throw core::ArchiveError("list positions for a different particle count");
    // A list is only ever built from finite positions (the build refuses others), so a saved
    // one that is not finite is a damaged archive, not a blown-up state.
    for (const auto* ref : {&x_ref, &wall_ref}) {
      for (const Vec3& x : *ref) {
        if (!std::isfinite(x[0] + x[1] + x[2]))
          throw core::ArchiveError("list positions that are not finite");
      }
    }
    std::swap(particles_.x, x_ref);
    build_pair_list();
    std::swap(particles_.x, x_ref);
    std::swap(particles_.x, wall_ref);
    wall_time_ = wall_ref_time;
    find_wall_candidates();
    std::swap(particles_.x, wall_ref);
    list_.set_drift(list_drift, common_drift);
    wall_cand_.drift.forget();
    const std::size_t pairs = history_.saved_pair_count();
    const std::size_t walls = history_.saved_wall_count();
    if (list_.pair_count() != pair_count || wall_cand_.key != cand_key ||
        history_.restore_pairs(particles_, list_) != pairs ||
        history_.restore_walls(particles_, wall_cand_) != walls)
      throw core::ArchiveError("the contact lists do not rebuild as saved");
  }
  // Else the next step rebuilds the lists; until then the springs wait in the store, by key.
  wall_time_ = time_;
  list_.set_builds(builds);
  wall_cand_.builds = wall_builds;
}

double Simulation::compute_forces(double spring_dt, double spread, Vec3 common) {
  contact::ContactStats pair, wall;
  {
    ScopedPhase timer(times_, Phase::kPairForces);
    pair = contact::pair_forces(particles_, list_, table_, history_.pair_springs(), pair_buffer_,
                                spring_dt, settings_.gravity, list_box_.any() ? &shifts_ : nullptr,
                                spread, common);
  }
  {
    ScopedPhase timer(times_, Phase::kWallForces);
    wall = contact::wall_forces(particles_, wall_cand_, walls_, table_, history_.wall_springs(),
                                wall_buffer_, spring_dt, wall_time_);
  }
  contacts_ = pair.contacts + wall.contacts;
  const double step_overlap = std::max(pair.max_overlap_ratio, wall.max_overlap_ratio);
  max_overlap_ratio_ = std::max(max_overlap_ratio_, step_overlap);
  return step_overlap;
}

integrate::Bounds Simulation::domain_bounds() const {
  // Infinite along a periodic axis, and along all when there is no domain.
  const bool domain = !(settings_.domain_lo == settings_.domain_hi);
  integrate::Bounds b;
  for (int a = 0; a < 3; ++a) {
    const bool checked = domain && !settings_.box.periodic[a];
    b.lo[a] = checked ? settings_.domain_lo[a] : -std::numeric_limits<double>::infinity();
    b.hi[a] = checked ? settings_.domain_hi[a] : std::numeric_limits<double>::infinity();
  }
  return b;
}

void Simulation::check_state(const integrate::BadState& counts, double step_overlap) const {
  const auto& p = particles_;
  const double t = static_cast<double>(step_ + 1) * settings_.time_step;
  auto where = [](const Vec3& x) {
    return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", x.x, x.y, x.z);
  };
  // The counts come from one vectorised pass on all threads; the first bad particle is then
  // found and named on one.
  const integrate::Bounds b = domain_bounds();
  const Vec3 &lo = b.lo, &hi = b.hi;
  for (std::size_t i = 0; counts.non_finite != 0 && i < p.size(); ++i) {
    if (integrate::count_bad_state(p, b, i, i + 1).non_finite != 0)
      throw core::SimulationError(fmt::format(
          "t = {:.9g} s: particle {} has a non-finite position, velocity or force (at {}, velocity "
          "({:.3g}, {:.3g}, {:.3g}) m/s)",
          t, p.id[i], where(p.x[i]), p.v[i].x, p.v[i].y, p.v[i].z));
  }
  auto outside = [&](std::size_t i, int a) { return p.x[i][a] < lo[a] || p.x[i][a] > hi[a]; };
  for (std::size_t i = 0; counts.outside != 0 && i < p.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (outside(i, a))
        throw core::SimulationError(fmt::format(
            "t = {:.9g} s: particle {} left the domain at {} ({} outside [{:.6g}, {:.6g}] m, "
            "simulation.domain), velocity ({:.3g}, {:.3g}, {:.3g}) m/s: it passed through a "
            "wall or was flung off (beads meant to leave need an [[outlets]] entry, which "
            "takes them out and records them)",
            t, p.id[i], where(p.x[i]), "xyz"[a], lo[a], hi[a], p.v[i].x, p.v[i].y, p.v[i].z));
    }
  }
  if (step_overlap <= settings_.max_overlap) return;
  // Find the deepest contact to name it, and what it is made of to say why.
  double worst = 0.0;
  std::string who;
  std::size_t mat_a = 0, mat_b = 0;
  double m_eff = 0.0, r_eff = 0.0, lighter = 0.0, d_min = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = list_.first[i]; k < list_.first[i + 1]; ++k) {
      const std::uint32_t j = list_.second[k];
      const double r =
          (p.radius[i] + p.radius[j] - core::norm(p.x[j] + shifts_[list_.image[k]] - p.x[i])) /
          (2.0 * std::min(p.radius[i], p.radius[j]));
      if (r > worst) {
        worst = r;
        who = fmt::format("particles {} and {} at {}", p.id[i], p.id[j], where(p.x[i]));
        mat_a = p.material[i];
        mat_b = p.material[j];
        m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
        r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        lighter = std::min(p.mass[i], p.mass[j]);
        d_min = 2.0 * std::min(p.radius[i], p.radius[j]);
      }
    }
  }
  for (std::size_t e = 0; e < wall_cand_.size(); ++e) {
    const std::uint32_t i = wall_cand_.particle[e];
    const geometry::Wall& w = walls_[wall_cand_.wall[e]];
    const double r =
        (p.radius[i] -
         geometry::nearest_at(w, p.x[i], wall_cand_.primitive[e], wall_time_).distance) /
        (2.0 * p.radius[i]);
    if (r > worst) {
      worst = r;
      who = fmt::format("particle {} and wall '{}' at {}", p.id[i], w.name, where(p.x[i]));
      mat_a = p.material[i];
      mat_b = w.material;
      m_eff = lighter = p.mass[i];
      r_eff = p.radius[i];
      d_min = 2.0 * p.radius[i];
    }
  }
  const std::string head = fmt::format(
      "t = {:.9g} s: {} overlap by {:.1f} % of the smaller diameter, beyond the limit "
      "simulation.max_overlap = {}",
      t, who, 100.0 * worst, settings_.max_overlap);
  // The cause: the initial state as given; a material too soft to carry its beads' own weight
  // within the limit; or else contacts too fast for the material and the time step.
  if (!prepared_ && step_ == 0)
    throw core::SimulationError(
        fmt::format("{}: they overlap so in the initial state, as the case places them (the "
                    "[[particles]], or the dump of [initial_state]): move them apart",
                    head));
  const double g = core::norm(settings_.gravity);
  const double rest =
      g > 0.0 && d_min > 0.0
          ? contact::rest_overlap(table_, mat_a, mat_b, m_eff, r_eff, lighter * g) / d_min
          : 0.0;
  if (rest > settings_.max_overlap)
    throw core::SimulationError(fmt::format(
        "{}: the material is too soft for its beads: under the weight of one bead alone the "
        "contact would rest {:.3g} % of the diameter deep; raise the Young's modulus (or the "
        "stiffness)",
        head, 100.0 * rest));
  throw core::SimulationError(
      fmt::format("{}: the contacts are too fast for this material and time step", head));
}

void Simulation::prepare() {
  // New forces replace those the pending half kicks are due from.
  if (kicks_behind_) {
    integrate::half_kick(particles_, settings_.time_step, owned_count());
    kicks_behind_ = false;
  }
  wall_time_ = time_;
  rebuild_neighbors();
  const double overlap = compute_forces(0.0, std::numeric_limits<double>::infinity(), {});
  ScopedPhase timer(times_, Phase::kIntegrate);
  check_state(integrate::count_bad_state(particles_, domain_bounds(), 0, owned_count()), overlap);
  prepared_ = true;
}

bool Simulation::any_rank(bool b) const {
  if (!domain_) return b;
  double any = b ? 1.0 : 0.0;
  domain_->comm().max({&any, 1});
  return any > 0.0;
}

void Simulation::sum_over_ranks(std::span<double> values) const {
  if (domain_) domain_->comm().sum(values);
}

void Simulation::max_over_ranks(std::span<double> values) const {
  if (domain_) domain_->comm().max(values);
}

SplitReport Simulation::split_report() const {
  SplitReport r;
  if (!domain_) return r;
  r.count = domain_->ranks();
  r.axis = domain_->axis();
  r.particles = domain_->owned_counts(owned_);
  const double busy = times_.total() - times_.seconds(Phase::kCommunicate);
  double most = busy, sum = busy;
  domain_->comm().max({&most, 1});
  domain_->comm().sum({&sum, 1});
  const double mean = sum / r.count;
  r.imbalance = mean > 0.0 ? most / mean : 1.0;
  return r;
}

state::ParticleStore Simulation::gathered(const core::Bytes& mine, bool at_root) const {
  state::ParticleStore all;
  const std::vector<core::Bytes> by_rank = !domain_  ? std::vector<core::Bytes>{mine}
                                           : at_root ? domain_->comm().gather(mine, 0)
                                                     : domain_->comm().all_gather(mine);
  for (const core::Bytes& b : by_rank) {
    core::ByteReader in(b);
    while (!in.at_end()) all.append_packed(in);
  }
  sort_by_id(all);
  if (kicks_behind_) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Vec3 v = integrate::velocity_at_step(all, settings_.time_step, i);
      all.w[i] = integrate::spin_at_step(all, settings_.time_step, i);
      all.v[i] = v;
    }
  }
  return all;
}

std::size_t Simulation::own_contact_count() const {
  if (!domain_) return contacts_;
  std::size_t n = 0;
  const auto& id = particles_.id;
  for_each_pair_contact([&](const PairContact& c) {
    const bool own_i = c.i < owned_, own_j = c.j < owned_;
    n += (own_i && own_j) || (own_i && !own_j && id[c.i] < id[c.j]) ||
         (own_j && !own_i && id[c.j] < id[c.i]);
  });
  for_each_wall_contact([&](const WallContact& c) { n += c.i < owned_; });
  return n;
}

core::Spread Simulation::global_spread(core::Spread s, bool any) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double v[7] = {any ? -s.lo.x : -kInf, any ? -s.lo.y : -kInf, any ? -s.lo.z : -kInf,
                 any ? s.hi.x : -kInf,  any ? s.hi.y : -kInf,  any ? s.hi.z : -kInf,
                 any ? s.spread2 : 0.0};
  domain_->comm().max(v);
  return {v[6], {-v[0], -v[1], -v[2]}, {v[3], v[4], v[5]}};
}

void Simulation::step() {
  if (!prepared_) prepare();
  const double dt = settings_.time_step;
  const double t_new = static_cast<double>(step_ + 1) * dt;
  // No particle moved further from the common drift than the one most off it, nor further
  // than that and the common drift together: the neighbour, wall and near-pair tests need no
  // pass over the particles until these bounds add up to their limits.
  double spread = 0.0;
  Vec3 common;
  {
    ScopedPhase timer(times_, Phase::kIntegrate);
    integrate::Drift drift = integrate::kick_drift(particles_, dt, drift_centre_, kicks_behind_,
                                                   domain_bounds(), owned_count());
    kicks_behind_ = false;  // at the half step until the forces are found
    // Before anything reads the new positions (a neighbour build refuses non-finite ones).
    check_state(drift.bad, 0.0);
    if (domain_) {
      ScopedPhase comm(times_, Phase::kCommunicate);
      if (!ghosts_dropped_) domain_->update_ghosts(particles_);
      // The drift's figures over every rank: a rank's bounds then hold for its ghosts too.
      drift.figures = global_spread(drift.figures, owned_ > 0);
    }
    spread = std::sqrt(drift.figures.spread2) * dt;
    common = drift_centre_ * dt;
    list_.drifted(spread, common);
    wall_cand_.drift.add(spread + core::norm(common));
    drift_centre_ = (drift.figures.lo + drift.figures.hi) * 0.5;
  }
  {
    // Updaters: a gate whose time has come is removed.
    ScopedPhase timer(times_, Phase::kUpdaters);
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      if (walls_[w].remove_time <= t_new) deactivate_wall(w);
    }
  }
  // The walls as they are at the new time: the forces are of the new positions.
  wall_time_ = t_new;
  {
    ScopedPhase timer(times_, Phase::kNeighbor);
    bool rebuild = topology_changed_ || list_.needs_rebuild(particles_);
    if (domain_) {
      ScopedPhase comm(times_, Phase::kCommunicate);
      rebuild = any_rank(rebuild);  // every rank rebuilds when one must
    }
    if (rebuild)
      rebuild_neighbors();
    else if (wall_cand_.needs_rebuild(particles_, owned_count(), walls_, wall_active_, wall_time_))
      rebuild_wall_candidates();
  }
  const double overlap = compute_forces(dt, spread, common);
  // The second half kicks wait for the next step's pass (also for whoever reads a state the
  // overlap check refuses), which checks the forces too.
  kicks_behind_ = true;
  check_state({}, overlap);
  ++step_;
  time_ = t_new;
}

}  // namespace talus::engine
