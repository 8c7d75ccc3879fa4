#include "talus/chute/flow_regime.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

namespace {

// The distance the mean speed has carried the flow by each sample (trapezoids from the first).
std::vector<double> travelled(const SectionMonitor& m) {
  std::vector<double> out;
  double x = 0.0;
  const auto& s = m.samples();
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (k > 0 && !std::isnan(s[k].speed) && !std::isnan(s[k - 1].speed))
      x += 0.5 * (s[k].speed + s[k - 1].speed) * (s[k].time - s[k - 1].time);
    out.push_back(x);
  }
  return out;
}

LayerSplit finished(LayerSplit r, double phi_bar) {
  if (r.samples == 0) {
    r.phi.fill(measure::kNoData);
    r.segregation_intensity = measure::kNoData;
    return r;
  }
  std::vector<double> phi;
  for (double p : r.phi)
    if (!std::isnan(p)) phi.push_back(p);
  r.segregation_intensity = measure::segregation_intensity(phi, phi_bar);
  return r;
}

}  // namespace

LayerSplit layers_after(const SectionMonitor& m, double distance, double phi_bar) {
  const std::vector<double> x = travelled(m);
  LayerSplit r;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < distance) continue;
    const MonitorSample& s = m.samples()[k];
    r.samples = 1;
    r.time = s.time;
    r.travelled = x[k];
    r.phi = s.layer_phi;
    r.volume = s.layer_volume;
    break;
  }
  return finished(r, phi_bar);
}

LayerSplit layers_over(const SectionMonitor& m, double from, double phi_bar) {
  const std::vector<double> x = travelled(m);
  LayerSplit r;
  std::array<double, 3> phi{}, count{};
  for (std::size_t k = 0; k < x.size(); ++k) {
    const MonitorSample& s = m.samples()[k];
    if (s.time < from) continue;
    ++r.samples;
    r.time = s.time;
    r.travelled = x[k];
    for (int l = 0; l < 3; ++l) {
      r.volume[l] += s.layer_volume[l];
      if (std::isnan(s.layer_phi[l])) continue;
      phi[l] += s.layer_phi[l];
      ++count[l];
    }
  }
  for (int l = 0; l < 3; ++l) {
    r.phi[l] = count[l] > 0.0 ? phi[l] / count[l] : measure::kNoData;
    if (r.samples) r.volume[l] /= static_cast<double>(r.samples);
  }
  return finished(r, phi_bar);
}

MonitorSpec regime_slab(const geometry::Chute& chute, const std::string& where) {
  const double length = chute.spec().length;
  if (where == "bed") return {0.5 * length, length, 0.01};
  if (where == "exit") return {length - 0.01, 0.02, 0.01};
  return {0.5 * length, 0.02, 0.01};
}

}  // namespace talus::chute
