#pragma once
// Coarse-graining (PHYSICS.md section 8; Goldhirsch 2010, Weinhart et al. 2012): a quantity
// carried by particles (mass, momentum, a contact's force times its branch) is spread over
// the nodes of a grid by a kernel W of width c, and a field at a node is the sum of what
// reached it, per unit volume.
//
// The kernels are one-dimensional, along each axis of the grid (a map over two axes takes
// their product, which for the Gaussian is the two-dimensional Gaussian); the directions a
// field is not resolved along are integrated over a region instead. Each particle's kernel is
// normalised on the grid itself: its weights times the node spacing add up to exactly one,
// so that the mass, momentum and stress spread over the nodes add up to what the particles
// carry, to rounding, whatever the spacing (the continuous kernel, sampled at a spacing near
// c, would miss by up to 1e-8).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace talus::measure {

enum class KernelShape : std::uint8_t { kGaussian, kLucy };

struct Kernel {
  KernelShape shape = KernelShape::kGaussian;
  double width = 0.0;  // c: the Gaussian's standard deviation (cut at 3c), or Lucy's radius

  double reach() const { return shape == KernelShape::kGaussian ? 3.0 * width : width; }
  // The kernel at distance r, up to its normalisation (which the grid restores): the Gaussian
  // exp(-r^2 / 2c^2), or Lucy's polynomial (1 + 3u)(1 - u)^3 of u = |r| / c (Lucy 1977).
  double operator()(double r) const {
    const double u = std::fabs(r) / width;
    if (shape == KernelShape::kGaussian) return u < 3.0 ? std::exp(-0.5 * u * u) : 0.0;
    return u < 1.0 ? (1.0 + 3.0 * u) * (1.0 - u) * (1.0 - u) * (1.0 - u) : 0.0;
  }
};

// One axis of a grid: nodes at origin + k spacing for k in [0, count); a periodic axis wraps
// with the period count * spacing (its nodes then sit at the cells' centres).
struct GridAxis {
  double origin = 0.0;
  double spacing = 0.0;
  std::size_t count = 0;
  bool periodic = false;

  double node(std::size_t k) const { return origin + static_cast<double>(k) * spacing; }
  double period() const { return static_cast<double>(count) * spacing; }
};

struct NodeWeight {
  std::size_t node = 0;
  double weight = 0.0;  // per metre: the weights of a point times the spacing add up to one
};

// The weights of the kernel at x on the nodes within its reach, into `out` (replaced). On a
// periodic axis the distance is to the nearest image. Nodes beyond a non-periodic axis' ends
// are left out and the rest renormalised; with no node within reach, the nearest one takes
// the whole weight. Empty when x lies beyond reach of a non-periodic axis.
inline void axis_weights(const GridAxis& a, const Kernel& w, double x,
                         std::vector<NodeWeight>& out) {
  out.clear();
  if (a.count == 0) return;
  const double reach = w.reach(), h = a.spacing;
  const auto first = static_cast<long>(std::ceil((x - reach - a.origin) / h));
  const auto last = static_cast<long>(std::floor((x + reach - a.origin) / h));
  const auto n = static_cast<long>(a.count);
  double sum = 0.0;
  for (long k = first; k <= last; ++k) {
    long node = k;
    if (a.periodic) {
      node = ((k % n) + n) % n;
    } else if (k < 0 || k >= n) {
      continue;
    }
    const double v = w(x - (a.origin + static_cast<double>(k) * h));
    if (v <= 0.0) continue;
    // With a period shorter than the reach, two images of one node add up.
    bool merged = false;
    for (NodeWeight& e : out) {
      if (e.node == static_cast<std::size_t>(node)) {
        e.weight += v;
        merged = true;
      }
    }
    if (!merged) out.push_back({static_cast<std::size_t>(node), v});
    sum += v;
  }
  if (sum > 0.0) {
    for (NodeWeight& e : out) e.weight /= sum * h;
    return;
  }
  long k = std::lround((x - a.origin) / h);
  if (a.periodic) {
    k = ((k % n) + n) % n;
  } else if (k < 0 || k >= n || std::fabs(x - a.node(static_cast<std::size_t>(k))) > reach + h) {
    return;
  }
  out.push_back({static_cast<std::size_t>(k), 1.0 / h});
}

}  // namespace talus::measure
