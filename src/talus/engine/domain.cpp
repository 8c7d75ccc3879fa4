#include "talus/engine/domain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "talus/core/error.hpp"

namespace talus::engine {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Histogram bins per rank for the balance: the cuts fall within 1/1024 of a slab of the
// equal shares.
constexpr std::size_t kBinsPerRank = 1024;

// The springs that arrived replace this rank's copies of them (the one sent is its owner's,
// which has had the whole contact); of two that arrived for one pair, the first is kept.
void merge_springs(std::vector<contact::SavedSpring>& mine,
                   const std::vector<contact::SavedSpring>& arrived) {
  if (arrived.empty()) return;
  std::unordered_set<std::uint64_t> keys;
  std::vector<contact::SavedSpring> kept;
  for (const auto& s : arrived) {
    if (keys.insert(s.key).second) kept.push_back(s);
  }
  std::erase_if(mine, [&](const contact::SavedSpring& s) { return keys.contains(s.key); });
  mine.insert(mine.end(), kept.begin(), kept.end());
}

}  // namespace

Domain::Domain(core::Comm& comm, int axis, const neighbor::PeriodicBox& box, double ghost_width)
    : comm_(comm),
      axis_(axis),
      periodic_(box.periodic[static_cast<std::size_t>(axis)]),
      box_lo_(box.lo[axis]),
      box_length_(box.length(axis)),
      ghost_width_(ghost_width) {
  const int n = ranks();
  cuts_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  if (periodic_) {
    even_periodic_cuts();
  } else {
    cuts_.front() = -kInf;
    cuts_.back() = kInf;
  }
}

void Domain::even_periodic_cuts() {
  const int n = ranks();
  if (box_length_ < 2.0 * ghost_width_ * n)
    throw core::SimulationError(fmt::format(
        "the periodic box is {:.6g} m long along {}, too short to split over {} ranks: each "
        "rank's slab must be two pair cut-offs ({:.6g} m) wide; run on at most {} ranks",
        box_length_, "xyz"[axis_], n, 2.0 * ghost_width_,
        std::max(1, static_cast<int>(box_length_ / (2.0 * ghost_width_)))));
  for (int r = 0; r <= n; ++r) cuts_[static_cast<std::size_t>(r)] = box_lo_ + box_length_ * r / n;
}

void Domain::widen_ghosts(double width) {
  if (width <= ghost_width_) return;
  ghost_width_ = width;
  if (!periodic_) return;
  for (int r = 0; r < ranks(); ++r) {
    if (cuts_[static_cast<std::size_t>(r) + 1] - cuts_[static_cast<std::size_t>(r)] <
        2.0 * ghost_width_) {
      even_periodic_cuts();
      return;
    }
  }
}

neighbor::PeriodicBox Domain::list_box(const neighbor::PeriodicBox& box) const {
  neighbor::PeriodicBox b = box;
  b.periodic[static_cast<std::size_t>(axis_)] = false;
  return b;
}

int Domain::owner(double c) const {
  // The interior cuts; a coordinate on a cut belongs to the slab above it.
  const auto first = cuts_.begin() + 1, last = cuts_.end() - 1;
  return static_cast<int>(std::upper_bound(first, last, c) - first);
}

bool Domain::owns(const core::Vec3& x) const {
  double c = x[axis_];
  if (periodic_) c = neighbor::wrap_into(c, box_lo_, box_length_);
  return owner(c) == rank();
}

void Domain::ranks_near(double c, int& first, int& last) const {
  first = owner(c - ghost_width_);
  last = owner(c + ghost_width_);
}

void Domain::balance(const state::ParticleStore& p, std::size_t owned) {
  const int n = ranks();
  if (n == 1) return;
  double lo = box_lo_, hi = box_lo_ + box_length_;
  if (!periodic_) {
    double ext[2] = {-kInf, -kInf};  // -min, max
    for (std::size_t i = 0; i < owned; ++i) {
      ext[0] = std::max(ext[0], -p.x[i][axis_]);
      ext[1] = std::max(ext[1], p.x[i][axis_]);
    }
    comm_.max(ext);
    lo = -ext[0];
    hi = ext[1];
    if (!(lo < hi)) return;  // no particles, or all at one coordinate: nothing to share out
  }
  const std::size_t bins = kBinsPerRank * static_cast<std::size_t>(n);
  const double width = (hi - lo) / static_cast<double>(bins);
  std::vector<double> count(bins, 0.0);
  for (std::size_t i = 0; i < owned; ++i) {
    double c = p.x[i][axis_];
    if (periodic_) c = neighbor::wrap_into(c, box_lo_, box_length_);
    const auto b = static_cast<std::size_t>(
        std::clamp((c - lo) / width, 0.0, static_cast<double>(bins) - 1.0));
    count[b] += 1.0;
  }
  comm_.sum(count);
  double total = 0.0;
  for (double k : count) total += k;
  if (total == 0.0) return;
  std::vector<double> cuts = cuts_;
  double below = 0.0;
  std::size_t b = 0;
  for (int r = 1; r < n; ++r) {
    const double target = total * r / n;
    while (b < bins && below + count[b] < target) below += count[b++];
    const double frac = b < bins && count[b] > 0.0 ? (target - below) / count[b] : 0.0;
    cuts[static_cast<std::size_t>(r)] = lo + (static_cast<double>(b) + frac) * width;
  }
  if (periodic_) {
    // Slabs narrower than two ghost widths would give a rank two images of a particle: such a
    // flow keeps the even cuts.
    for (int r = 0; r < n; ++r) {
      if (cuts[static_cast<std::size_t>(r) + 1] - cuts[static_cast<std::size_t>(r)] <
          2.0 * ghost_width_)
        return;
    }
  }
  cuts_ = cuts;
}

void Domain::keep_own(state::ParticleStore& p) const {
  std::vector<char> other(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) other[i] = !owns(p.x[i]);
  p.remove_flagged(other);
}

void Domain::migrate(state::ParticleStore& p, std::vector<contact::SavedSpring>& pairs,
                     std::vector<contact::SavedSpring>& walls) {
  const auto n = static_cast<std::size_t>(ranks());
  std::vector<std::vector<std::uint32_t>> leaving(n);
  std::unordered_map<std::uint32_t, int> going;  // id -> new owner
  std::vector<char> left(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int d = owner(p.x[i][axis_]);
    if (d == rank()) continue;
    leaving[static_cast<std::size_t>(d)].push_back(static_cast<std::uint32_t>(i));
    going.emplace(p.id[i], d);
    left[i] = 1;
  }
  std::vector<std::vector<contact::SavedSpring>> pair_out(n), wall_out(n);
  if (!going.empty()) {
    for (const auto& s : pairs) {
      const auto a = going.find(static_cast<std::uint32_t>(s.key >> 32));
      const auto b = going.find(static_cast<std::uint32_t>(s.key & 0xffffffffu));
      if (a != going.end()) pair_out[static_cast<std::size_t>(a->second)].push_back(s);
      if (b != going.end() && (a == going.end() || a->second != b->second))
        pair_out[static_cast<std::size_t>(b->second)].push_back(s);
    }
    for (const auto& s : walls) {
      const auto a = going.find(static_cast<std::uint32_t>(s.key & 0xffffffffu));
      if (a != going.end()) wall_out[static_cast<std::size_t>(a->second)].push_back(s);
    }
  }
  std::vector<core::Bytes> out(n);
  for (std::size_t r = 0; r < n; ++r) {
    core::append_bytes(out[r], static_cast<std::uint64_t>(leaving[r].size()));
    for (std::uint32_t i : leaving[r]) p.pack(i, out[r]);
    core::append_vector(out[r], pair_out[r]);
    core::append_vector(out[r], wall_out[r]);
  }
  p.remove_flagged(left);
  const std::vector<core::Bytes> in = comm_.all_to_all(out);
  std::vector<contact::SavedSpring> pair_in, wall_in;
  for (const core::Bytes& message : in) {
    core::ByteReader r(message);
    const auto count = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < count; ++k) p.append_packed(r);
    r.append_to(pair_in);
    r.append_to(wall_in);
  }
  merge_springs(pairs, pair_in);
  merge_springs(walls, wall_in);
}

void Domain::make_ghosts(state::ParticleStore& p) {
  const auto n = static_cast<std::size_t>(ranks());
  owned_ = p.size();
  send_slots_.assign(n, {});
  send_shift_.assign(n, {});
  const double shifts[3] = {0.0, box_length_, -box_length_};
  const int images = periodic_ ? 3 : 1;
  for (std::size_t i = 0; i < owned_; ++i) {
    for (int s = 0; s < images; ++s) {
      const double c = p.x[i][axis_] + shifts[s];
      if (periodic_ && (c < box_lo_ - ghost_width_ || c >= box_lo_ + box_length_ + ghost_width_))
        continue;
      int first = 0, last = 0;
      ranks_near(c, first, last);
      for (int r = first; r <= last; ++r) {
        const auto k = static_cast<std::size_t>(r);
        if (r == rank() || c < cuts_[k] - ghost_width_ || c >= cuts_[k + 1] + ghost_width_)
          continue;
        send_slots_[k].push_back(static_cast<std::uint32_t>(i));
        send_shift_[k].push_back(shifts[s]);
      }
    }
  }
  std::vector<core::Bytes> out(n);
  for (std::size_t r = 0; r < n; ++r) {
    core::append_bytes(out[r], static_cast<std::uint64_t>(send_slots_[r].size()));
    for (std::size_t q = 0; q < send_slots_[r].size(); ++q) {
      const std::uint32_t i = send_slots_[r][q];
      const double c = p.x[i][axis_];
      p.x[i][axis_] = c + send_shift_[r][q];
      p.pack(i, out[r]);
      p.x[i][axis_] = c;
    }
  }
  const std::vector<core::Bytes> in = comm_.all_to_all(out);
  to_.clear();
  from_.clear();
  recv_count_.clear();
  std::vector<std::vector<std::uint32_t>> slots;
  std::vector<std::vector<double>> shift;
  for (std::size_t r = 0; r < n; ++r) {
    if (send_slots_[r].empty()) continue;
    to_.push_back(static_cast<int>(r));
    slots.push_back(std::move(send_slots_[r]));
    shift.push_back(std::move(send_shift_[r]));
  }
  send_slots_ = std::move(slots);
  send_shift_ = std::move(shift);
  for (std::size_t r = 0; r < n; ++r) {
    core::ByteReader rd(in[r]);
    const auto count = rd.get<std::uint64_t>();
    if (count == 0) continue;
    from_.push_back(static_cast<int>(r));
    recv_count_.push_back(count);
    for (std::uint64_t k = 0; k < count; ++k) p.append_packed(rd);
  }
  ghosts_ = p.size() - owned_;
  constexpr std::size_t kRecord = 9 * sizeof(double);  // x, v, w
  send_buf_.resize(to_.size());
  for (std::size_t k = 0; k < to_.size(); ++k) send_buf_[k].resize(send_slots_[k].size() * kRecord);
  recv_buf_.resize(from_.size());
  for (std::size_t k = 0; k < from_.size(); ++k) recv_buf_[k].resize(recv_count_[k] * kRecord);
}

void Domain::update_ghosts(state::ParticleStore& p) {
  for (std::size_t k = 0; k < to_.size(); ++k) {
    auto* out = reinterpret_cast<double*>(send_buf_[k].data());
    const auto& slots = send_slots_[k];
    const auto& shift = send_shift_[k];
    for (std::size_t q = 0; q < slots.size(); ++q, out += 9) {
      const std::uint32_t i = slots[q];
      if (i == kParked) {
        for (int a = 0; a < 9; ++a) out[a] = 0.0;
        out[axis_] = shift[q];  // where remove_owned parked it
        continue;
      }
      core::Vec3 x = p.x[i];
      x[axis_] = x[axis_] + shift[q];
      for (int a = 0; a < 3; ++a) {
        out[a] = x[a];
        out[3 + a] = p.v[i][a];
        out[6 + a] = p.w[i][a];
      }
    }
  }
  comm_.exchange(to_, send_buf_, from_, recv_buf_);
  std::size_t g = owned_;
  for (std::size_t k = 0; k < from_.size(); ++k) {
    const auto* in = reinterpret_cast<const double*>(recv_buf_[k].data());
    for (std::size_t q = 0; q < recv_count_[k]; ++q, ++g, in += 9) {
      for (int a = 0; a < 3; ++a) {
        p.x[g][a] = in[a];
        p.v[g][a] = in[3 + a];
        p.w[g][a] = in[6 + a];
      }
    }
  }
}

void Domain::remove_owned(const state::ParticleStore& p, std::span<const std::uint32_t> slot_after,
                          std::size_t owned) {
  for (std::size_t k = 0; k < send_slots_.size(); ++k) {
    for (std::size_t q = 0; q < send_slots_[k].size(); ++q) {
      std::uint32_t& i = send_slots_[k][q];
      if (i == kParked) continue;
      if (slot_after[i] == state::ParticleStore::kRemoved) {
        // Out along the axis by the particle's id: no two parked ghosts within four ghost
        // widths of each other, on any rank, nor within 10^5 m of the particles.
        send_shift_[k][q] = kParkedAt + 4.0 * ghost_width_ * static_cast<double>(p.id[i]);
        i = kParked;
      } else {
        i = slot_after[i];
      }
    }
  }
  owned_ = owned;
}

std::vector<double> Domain::owned_counts(std::size_t owned) const {
  std::vector<double> count(static_cast<std::size_t>(ranks()), 0.0);
  count[static_cast<std::size_t>(rank())] = static_cast<double>(owned);
  comm_.sum(count);
  return count;
}

}  // namespace talus::engine
