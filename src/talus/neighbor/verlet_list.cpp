#include "talus/neighbor/verlet_list.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>

#include <limits>

#include "talus/core/error.hpp"
#include "talus/core/parallel.hpp"
#include "talus/core/vector_clones.hpp"

namespace talus::neighbor {

using core::Vec3;

namespace {

// A run of candidate cells [ca, cb] of the grid, all at one image shift.
struct CellRun {
  std::size_t ca, cb;
  std::uint8_t code;
};

// The runs of candidate cells around the cell at grid coordinates c (index `own`): the 27
// cells around as 9 rows along grid axis 0, wrapped through the period where an axis is
// periodic. Cells next to each other along axis 0 are next to each other in the grid, so a
// row's cells hold one contiguous run of candidates (split where the row wraps). In cell order
// the cells before `own` hold no partner. Returns how many runs.
std::size_t stencil_runs(const CellGrid& grid, const int (&c)[3], std::size_t own, bool cell_order,
                         const bool (&periodic)[3], CellRun (&runs_out)[27]) {
  const int n0 = grid.dim(0);
  std::size_t n_runs = 0;
  for (int d2 = -1; d2 <= 1; ++d2) {
    for (int d1 = -1; d1 <= 1; ++d1) {
      int cell[3] = {0, c[1] + d1, c[2] + d2}, shift[3] = {0, 0, 0};
      bool inside = true;
      for (int g = 1; g < 3; ++g) {
        if (cell[g] < 0 || cell[g] >= grid.dim(g)) {
          if (!periodic[g]) inside = false;
          shift[g] = cell[g] < 0 ? -1 : 1;
          cell[g] -= shift[g] * grid.dim(g);
        }
      }
      if (!inside) continue;
      const std::size_t row = grid.index(0, cell[1], cell[2]);
      // Cells [c_lo, c_hi] of the row without a shift along it, and the wrapped ones.
      const int c_lo = std::max(c[0] - 1, 0), c_hi = std::min(c[0] + 1, n0 - 1);
      struct Run {
        int a, b, shift;
      } runs[3] = {{c_lo, c_hi, 0}, {n0 - 1, n0 - 1, -1}, {0, 0, 1}};
      const bool wrap_lo = c[0] == 0 && periodic[0];
      const bool wrap_hi = c[0] == n0 - 1 && periodic[0];
      for (int r = 0; r < 3; ++r) {
        if ((r == 1 && !wrap_lo) || (r == 2 && !wrap_hi)) continue;
        std::size_t ca = row + runs[r].a;
        const std::size_t cb = row + runs[r].b;
        if (cell_order) {
          if (cb < own) continue;
          ca = std::max(ca, own);
        }
        // The image shift by world axis.
        int by_axis[3];
        by_axis[grid.axis(0)] = runs[r].shift;
        by_axis[grid.axis(1)] = shift[1];
        by_axis[grid.axis(2)] = shift[2];
        runs_out[n_runs++] = {ca, cb, PeriodicBox::image_code(by_axis[0], by_axis[1], by_axis[2])};
      }
    }
  }
  return n_runs;
}

// What the rows of a block of particles are found from.
struct RowSearch {
  const state::ParticleStore& p;
  const CellGrid& grid;
  const std::array<Vec3, 27>& shifts;
  double skin;
  bool cell_order;   // particles stored in cell order (see VerletList::build)
  bool periodic[3];  // along the grid's axes
  bool partners;     // particles after the rows' (a split run's ghosts): CellGrid::others_from
};

// The rows of particles [lo, hi): each row's partners, sorted, appended to `out` as
// (partner << 8 | image code), and each row's length in first[i + 1]; `found` is scratch.
void find_rows(const RowSearch& s, std::size_t lo, std::size_t hi,
               std::vector<std::uint64_t>& found, std::vector<std::uint64_t>& out,
               std::vector<std::uint32_t>& first) {
  const auto& start = s.grid.start();
  const auto& items = s.grid.items();
  const Vec3* const x = s.p.x.data();
  const double* const radius = s.p.radius.data();
  const double* const inv_mass = s.p.inv_mass.data();
  const bool cell_order = s.cell_order;
  std::size_t nf = 0;  // partners found for the row so far, in found[0 .. nf)
  // Candidates j in items[ka .. kb), all at the same image shift. Each is written at the end of
  // the found ones, which advances only if it is a partner: no branch on the outcome, which is
  // as good as random.
  // `direct`: k is the slot (cell order), and every candidate comes after i.
  auto scan = [&](std::size_t i, std::uint32_t ka, std::uint32_t kb, std::uint8_t code,
                  bool direct) {
    if (found.size() < nf + (kb - ka) + 1) found.resize(2 * (nf + (kb - ka) + 1));
    std::uint64_t* const row = found.data();
    const Vec3 xi = x[i] - s.shifts[code];
    const double ri = radius[i] + s.skin;
    const bool i_fixed = inv_mass[i] == 0.0;
    for (std::uint32_t k = ka; k < kb; ++k) {
      const std::uint32_t j = direct ? k : items[k];
      const double cut = ri + radius[j];
      const bool partner = core::norm2(x[j] - xi) < cut * cut && (direct || j > i) &&
                           !(i_fixed && inv_mass[j] == 0.0);  // two fixed spheres
      row[nf] = (static_cast<std::uint64_t>(j) << 8) | code;
      nf += partner;
    }
  };
  const auto& others_from = s.grid.others_from();
  const auto& firsts_before = s.grid.firsts_before();
  // The runs of candidate cells are the same for every particle of one cell (in cell order,
  // all but the start of the own cell's run, which is the particle after it): found once per
  // cell.
  CellRun cell_runs[27], all_runs[27];
  std::size_t n_runs = 0, n_all = 0;
  std::size_t runs_of = ~std::size_t{0};  // the cell they are for
  // In cell order with partners after the rows: the rows' particles of the cells from i's on
  // as above (by slot), and the partners in all 27 (each after every row).
  const bool two_kinds = cell_order && s.partners;
  for (std::size_t i = lo; i < hi; ++i) {
    const int c[3] = {s.grid.coord(x[i], 0), s.grid.coord(x[i], 1), s.grid.coord(x[i], 2)};
    const std::size_t own = s.grid.index(c[0], c[1], c[2]);
    nf = 0;
    if (own != runs_of) {
      runs_of = own;
      n_runs = stencil_runs(s.grid, c, own, cell_order, s.periodic, cell_runs);
      if (two_kinds) n_all = stencil_runs(s.grid, c, own, false, s.periodic, all_runs);
    }
    if (two_kinds) {
      for (std::size_t r = 0; r < n_runs; ++r) {
        const CellRun& run = cell_runs[r];
        const std::uint32_t ka =
            run.ca == own ? static_cast<std::uint32_t>(i + 1) : firsts_before[run.ca];
        scan(i, ka, firsts_before[run.cb + 1], run.code, true);
      }
      for (std::size_t r = 0; r < n_all; ++r) {
        for (std::size_t cell = all_runs[r].ca; cell <= all_runs[r].cb; ++cell)
          scan(i, others_from[cell], start[cell + 1], all_runs[r].code, false);
      }
    } else {
      for (std::size_t r = 0; r < n_runs; ++r) {
        const CellRun& run = cell_runs[r];
        const std::uint32_t ka =
            cell_order && run.ca == own ? static_cast<std::uint32_t>(i + 1) : start[run.ca];
        scan(i, ka, start[run.cb + 1], run.code, cell_order);
      }
    }
    // Partners in ascending order: the list, and so the force sums, do not depend on the
    // grid's layout. (In cell order they mostly come out sorted already.)
    const auto row_end = found.begin() + static_cast<std::ptrdiff_t>(nf);
    if (!std::is_sorted(found.begin(), row_end)) std::sort(found.begin(), row_end);
    out.insert(out.end(), found.begin(), row_end);
    first[i + 1] = static_cast<std::uint32_t>(nf);  // the row's length, for now
  }
}

// With fewer than 3 cells along a periodic axis a neighbour cell would be visited twice
// through the period.
void require_three_cells(const CellGrid& grid, const PeriodicBox& box, double reach) {
  for (int g = 0; g < 3; ++g) {
    const int a = grid.axis(g);
    if (box.periodic[a] && grid.dim(g) < 3)
      throw core::SimulationError(
          fmt::format("the periodic box is {:.4g} m along axis {}, less than 3 cut-offs "
                      "({:.4g} m each)",
                      box.length(a), "xyz"[a], reach));
  }
}

}  // namespace

void VerletList::build(const state::ParticleStore& p, double skin, const PeriodicBox& box,
                       std::size_t rows) {
  const std::size_t n = p.size();
  rows = std::min(rows, n);
  skin_ = skin;
  ++builds_;
  drift_.reset();
  // Sized, not cleared: the threads fill them, each its own block (a cleared vector would be
  // zeroed whole again on one thread).
  x_at_build_.resize(n);
  first.resize(n + 1);
  first[0] = 0;
  if (n == 0) {
    second.clear();
    owner.clear();
    image.clear();
    return;
  }

  // The grid covers only the particles' bounding box (the box along periodic axes); a cell is
  // at least one cut-off wide.
  const double reach = cutoff(p, skin);
  grid_.build(p, reach, box, rows);
  require_three_cells(grid_, box, reach);
  const auto shifts = box.shifts();
  // Particles stored in cell order (Simulation re-orders them so before a build): then every
  // partner j > i lies in i's own cell or in a cell of higher index, and the cells of lower
  // index, half the stencil, need not be visited at all; and a cell's particles are the
  // slots start[c] .. start[c + 1] themselves.
  // With partners after the rows (a split run's ghosts), each cell lists its rows' particles
  // first: those in cell order are in the slots firsts_before[c] on, cell by cell.
  const bool partners = rows < n;
  bool cell_order = true;
  if (!partners) {
    for (std::size_t k = 0; k < n && cell_order; ++k) cell_order = grid_.items()[k] == k;
  } else {
    const auto& start = grid_.start();
    for (std::size_t c = 0; c + 1 < start.size() && cell_order; ++c) {
      for (std::uint32_t k = start[c]; k < grid_.others_from()[c] && cell_order; ++k)
        cell_order = grid_.items()[k] == grid_.firsts_before()[c] + (k - start[c]);
    }
  }
  const RowSearch search{
      p,
      grid_,
      shifts,
      skin,
      cell_order,
      {box.periodic[grid_.axis(0)], box.periodic[grid_.axis(1)], box.periodic[grid_.axis(2)]},
      partners};
  // Rows are independent: each thread finds those of a contiguous block of particles into
  // its own buffer, and once all are found puts its block in place after the blocks before
  // it, so the list is the same for any thread count. Each thread writes only its own block's
  // part of the list and of the positions at the build.
  const int teams = core::team_for(rows, kParallelBuildMin);
  rows_.resize(static_cast<std::size_t>(teams));
  for (Rows& r : rows_) r.out.clear();  // a block OpenMP does not start adds no rows
  core::in_blocks(rows, teams, [&](std::size_t t, std::size_t lo, std::size_t hi) {
    std::vector<std::uint64_t>& out = rows_[t].out;
    find_rows(search, lo, hi, rows_[t].found, out, first);
    std::copy(p.x.data() + lo, p.x.data() + hi,
              x_at_build_.begin() + static_cast<std::ptrdiff_t>(lo));
#pragma omp barrier
    if (t == 0) {
      std::size_t pairs = 0;
      for (const Rows& r : rows_) pairs += r.out.size();
      second.resize(pairs);
      owner.resize(pairs);
      image.resize(pairs);
    }
#pragma omp barrier
    std::size_t at = 0;  // where the block's pairs start: after the blocks before it
    for (std::size_t u = 0; u < t; ++u) at += rows_[u].out.size();
    for (std::size_t k = 0; k < out.size(); ++k) {
      second[at + k] = static_cast<std::uint32_t>(out[k] >> 8);
      image[at + k] = static_cast<std::uint8_t>(out[k] & 0xff);
    }
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t end = at + first[i + 1];
      std::fill(owner.begin() + static_cast<std::ptrdiff_t>(at),
                owner.begin() + static_cast<std::ptrdiff_t>(end), static_cast<std::uint32_t>(i));
      first[i + 1] = static_cast<std::uint32_t>(end);
      at = end;
    }
  });
  // The partners only: empty rows.
  std::copy(p.x.data() + rows, p.x.data() + n,
            x_at_build_.begin() + static_cast<std::ptrdiff_t>(rows));
  std::fill(first.begin() + static_cast<std::ptrdiff_t>(rows) + 1, first.end(), first[rows]);
}

void VerletList::remove_particles(std::span<const std::uint32_t> slot_after,
                                  std::vector<std::uint32_t>& kept) {
  constexpr std::uint32_t kRemoved = state::ParticleStore::kRemoved;
  kept.clear();
  // In place: row i moves to a slot no later than i, and pair k to a position no later than k.
  std::size_t n_left = 0;
  std::uint32_t k_out = 0;
  for (std::size_t i = 0; i < slot_after.size(); ++i) {
    const std::uint32_t row_begin = first[i], row_end = first[i + 1];
    if (slot_after[i] == kRemoved) continue;
    first[n_left] = k_out;
    for (std::uint32_t k = row_begin; k < row_end; ++k) {
      const std::uint32_t j = slot_after[second[k]];
      if (j == kRemoved) continue;
      second[k_out] = j;
      owner[k_out] = static_cast<std::uint32_t>(n_left);
      image[k_out] = image[k];
      kept.push_back(k);
      ++k_out;
    }
    ++n_left;
  }
  first[n_left] = k_out;
  first.resize(n_left + 1);
  state::ParticleStore::keep_slots(x_at_build_, slot_after);
  second.resize(k_out);
  owner.resize(k_out);
  image.resize(k_out);
}

double VerletList::cutoff(const state::ParticleStore& p, double skin) {
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  return 2.0 * r_max + skin;
}

bool VerletList::needs_rebuild(const state::ParticleStore& p) {
  if (p.size() != x_at_build_.size()) return true;
  return p.size() > 0 && drift_.beyond(p.x, x_at_build_, 0.5 * skin_);
}

bool FlowDrift::beyond(const std::vector<Vec3>& x, const std::vector<Vec3>& ref, double limit) {
  if (bound_.surely_within(limit)) return false;
  // The displacements' bounding box and their largest distance from the common displacement,
  // then the largest from the box's centre.
  const core::Spread about_common = displacements(x, ref, common_);
  const Vec3 box_centre = (about_common.lo + about_common.hi) * 0.5;
  const core::Spread about_box = displacements(x, ref, box_centre);
  const bool box_better = about_box.spread2 < about_common.spread2;
  const double spread = std::sqrt(box_better ? about_box.spread2 : about_common.spread2);
  if (spread > limit) return true;
  bound_.reset(spread);
  if (box_better) common_ = box_centre;
  return false;
}

namespace {

TALUS_VECTOR_CLONES core::SpreadBits displacement_block(const Vec3* x, const Vec3* ref, Vec3 centre,
                                                        std::size_t lo, std::size_t hi) {
  core::SpreadLanes spread(centre);
  std::size_t i = lo;
  for (; i + core::kQuad <= hi; i += core::kQuad) {
    spread.add(core::load_quad(x + i) - core::load_quad(ref + i));
  }
  for (; i < hi; ++i) spread.add(x[i] - ref[i]);
  return spread.bits();
}

}  // namespace

core::Spread displacements(std::span<const Vec3> x, std::span<const Vec3> ref, const Vec3& centre) {
  const std::size_t n = x.size();
  return core::joined_over_blocks<core::SpreadBits>(n, core::team_for(n, kParallelBuildMin),
                                                    [&](std::size_t lo, std::size_t hi) {
                                                      return displacement_block(
                                                          x.data(), ref.data(), centre, lo, hi);
                                                    })
      .figures();
}

}  // namespace talus::neighbor
