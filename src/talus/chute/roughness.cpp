#include "talus/chute/roughness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/core/rng.hpp"
#include "talus/insert/random_fill.hpp"

namespace talus::chute {

namespace {
// The separation d along a periodic axis of period L, taken to the nearest image.
double nearest_image(double d, double period) { return d - period * std::round(d / period); }
}  // namespace

std::vector<state::ParticleInit> roughness_spheres(const geometry::Chute& chute,
                                                   const chute::RoughnessSpec& spec) {
  const auto& c = *chute.spec().section;
  const double length = chute.spec().length, perimeter = c.perimeter();
  const double r = 0.5 * spec.diameter;
  // A periodic chute's roughness repeats along s, and across t on a flat base.
  const bool wrap_s = chute.spec().periodic, wrap_u = wrap_s && c.is_flat();
  auto place = [&](double s, double u) {
    const geometry::Point2 q = c.at_arc_length(u);
    state::ParticleInit p;
    p.species = spec.species;
    p.material = spec.material;
    p.radius = r;
    p.position = {s, q.t, q.n + chute.spec().base->elevation(s)};
    p.fixed = true;
    return p;
  };
  std::vector<state::ParticleInit> out;
  if (spec.regular) {
    // Square grid in (s, u) of spacing a: coverage = pi r^2 / a^2.
    const double a = std::sqrt(core::kPi * r * r / spec.coverage);
    if (a < spec.diameter)
      throw insert::FillError(
          fmt::format("roughness coverage {} needs spheres closer than a diameter "
                      "(regular grids reach at most {:.3f})",
                      spec.coverage, core::kPi / 4.0));
    if (!wrap_s) {
      for (double s = 0.5 * a; s < length; s += a)
        for (double u = 0.5 * a; u < perimeter; u += a) out.push_back(place(s, u));
      return out;
    }
    // Periodic: a whole number of spacings per period (the nearest to a, and at least a
    // diameter), so that the grid runs on across the seam.
    const auto cells = [&](double period) {
      return std::max(1.0, std::min(std::round(period / a), std::floor(period / spec.diameter)));
    };
    const double ns = cells(length), as = length / ns;
    const double nu = wrap_u ? cells(perimeter) : 0.0, au = wrap_u ? perimeter / nu : a;
    for (double k = 0; k < ns; ++k)
      for (double u = 0.5 * au; u < perimeter; u += au) out.push_back(place((k + 0.5) * as, u));
    return out;
  }
  if (spec.coverage > 0.5)
    throw insert::FillError(
        fmt::format("random roughness coverage {} is above 0.5, near the jamming "
                    "limit of random placement (0.547); use pattern = \"regular\"",
                    spec.coverage));
  const auto n = static_cast<std::size_t>(
      std::llround(spec.coverage * length * perimeter / (core::kPi * r * r)));
  core::Rng rng(spec.seed);
  // Random sequential placement in the (s, u) plane, kept apart by a diameter there.
  const double cell = spec.diameter;
  const int ns = static_cast<int>(std::ceil(length / cell)),
            nu = static_cast<int>(std::ceil(perimeter / cell));
  std::vector<std::vector<std::pair<double, double>>> grid(static_cast<std::size_t>(ns) * nu);
  for (std::size_t k = 0; k < n; ++k) {
    bool ok = false;
    for (int attempt = 0; attempt < 1000 && !ok; ++attempt) {
      const double s = rng.uniform(0.0, length), u = rng.uniform(0.0, perimeter);
      const int cs = std::min(ns - 1, static_cast<int>(s / cell)),
                cu = std::min(nu - 1, static_cast<int>(u / cell));
      ok = true;
      for (int di = -1; di <= 1 && ok; ++di)
        for (int dj = -1; dj <= 1 && ok; ++dj) {
          const int i = wrap_s ? (cs + di + ns) % ns : cs + di;
          const int j = wrap_u ? (cu + dj + nu) % nu : cu + dj;
          if (i < 0 || i >= ns || j < 0 || j >= nu) continue;
          for (const auto& [s2, u2] : grid[static_cast<std::size_t>(i) * nu + j]) {
            const double ds = wrap_s ? nearest_image(s - s2, length) : s - s2;
            const double du = wrap_u ? nearest_image(u - u2, perimeter) : u - u2;
            if (std::hypot(ds, du) < spec.diameter) ok = false;
          }
        }
      if (ok) {
        grid[static_cast<std::size_t>(cs) * nu + cu].push_back({s, u});
        out.push_back(place(s, u));
      }
    }
    if (!ok)
      throw insert::FillError(fmt::format("could not place roughness sphere {} of {}", k + 1, n));
  }
  return out;
}

}  // namespace talus::chute
