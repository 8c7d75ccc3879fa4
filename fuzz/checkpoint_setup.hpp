#pragma once
// The small case and chute the checkpoint fuzz target restores into, shared with the tool
// that writes its seed corpus (make_checkpoint_seeds).

#include <memory>

#include "talus/geometry/chute.hpp"
#include "talus/config/case_file.hpp"

namespace talus_fuzz {


inline constexpr const char* kCase = R"([simulation]
time_step = 1e-5
end_time = 0.01
[[materials]]
name = "glass"
density = 2500.0
youngs_modulus = 5e6
poisson_ratio = 0.45
[[contacts]]
between = ["glass", "glass"]
restitution = 0.9
friction = 0.3
[[particles]]
material = "glass"
diameter = 0.002
position = [0.0, 0.0, 0.0011]
[[particles]]
material = "glass"
diameter = 0.002
position = [0.00205, 0.0, 0.0011]
[[particles]]
material = "glass"
diameter = 0.002
position = [0.001, 0.0, 0.0033]
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
)";

inline const talus::config::Case& fuzz_case() {
  static const talus::config::Case c = talus::config::parse_case(kCase, "fuzz-checkpoint.toml");
  return c;
}

inline const talus::geometry::Chute& fuzz_chute() {
  static const talus::geometry::Chute chute = [] {
    talus::geometry::ChuteSpec spec;
    spec.length = 0.4;
    spec.inclination_deg = 30.0;
    spec.section = std::make_shared<talus::geometry::CrossSection>(
        talus::geometry::CrossSection::semicircle(0.04));
    spec.base = std::make_shared<talus::geometry::BaseProfile>(
        talus::geometry::BaseProfile::straight());
    spec.gate = 0.15;
    return talus::geometry::Chute(spec);
  }();
  return chute;
}

}  // namespace talus_fuzz