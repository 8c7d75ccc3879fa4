#pragma once

#include <string_view>

namespace talus::core {

// From the CMake project version.
inline constexpr std::string_view kVersion = TALUS_VERSION;

}  // namespace talus::core
