#include "talus/chute/flow_regime.hpp"

#include <algorithm>
#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/measure/segregation.hpp"

namespace talus::chute {

FlowRegime flow_regime(const SectionMonitor& m, const geometry::Chute& chute, std::string where,
                       double from) {
  FlowRegime r;
  r.where = std::move(where);
  r.position = m.spec().position;
  std::size_t most = 0;
  for (const MonitorSample& s : m.samples()) {
    std::size_t n = 0;
    for (std::size_t c : s.count) n += c;
    most = std::max(most, n);
  }
  double weight = 0.0, depth = 0.0, packing = 0.0, speed = 0.0, diameter = 0.0;
  for (const MonitorSample& s : m.samples()) {
    std::size_t n = 0;
    for (std::size_t c : s.count) n += c;
    if (s.time < from || n == 0 || 20 * n < most) continue;
    const double w = static_cast<double>(n);
    weight += w;
    depth += w * s.depth;
    packing += w * s.packing;
    speed += w * s.speed;
    diameter += w * s.diameter;
    ++r.samples;
  }
  if (r.samples == 0) {
    r.depth = r.packing = r.speed = r.froude = r.inertial = measure::kNoData;
    return r;
  }
  r.depth = depth / weight;
  r.packing = packing / weight;
  r.speed = speed / weight;
  const double g_n =
      chute.spec().gravity * std::cos(chute.spec().inclination_deg * core::kPi / 180.0);
  r.froude = r.speed / std::sqrt(g_n * r.depth);
  const double shear = 5.0 * r.speed / (3.0 * r.depth);
  r.inertial = shear * (diameter / weight) / std::sqrt(r.packing * g_n * r.depth / 2.0);
  return r;
}

MonitorSpec regime_slab(const geometry::Chute& chute, const std::string& where) {
  const double length = chute.spec().length;
  if (where == "bed") return {0.5 * length, length, 0.01};
  if (where == "exit") return {length - 0.01, 0.02, 0.01};
  return {0.5 * length, 0.02, 0.01};
}

}  // namespace talus::chute
