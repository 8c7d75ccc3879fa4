#include "talus/chute/roughness.hpp"

#include <fmt/format.h>

#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/core/rng.hpp"
#include "talus/insert/random_fill.hpp"

namespace talus::chute {

std::vector<state::ParticleInit> roughness_spheres(const geometry::Chute& chute,
                                                   const chute::RoughnessSpec& spec) {
  const auto& c = *chute.spec().section;
  const double length = chute.spec().length, perimeter = c.perimeter();
  const double r = 0.5 * spec.diameter;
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
    for (double s = 0.5 * a; s < length; s += a)
      for (double u = 0.5 * a; u < perimeter; u += a) out.push_back(place(s, u));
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
      for (int i = std::max(0, cs - 1); i <= std::min(ns - 1, cs + 1) && ok; ++i)
        for (int j = std::max(0, cu - 1); j <= std::min(nu - 1, cu + 1) && ok; ++j)
          for (const auto& [s2, u2] : grid[static_cast<std::size_t>(i) * nu + j])
            if (std::hypot(s - s2, u - u2) < spec.diameter) ok = false;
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
