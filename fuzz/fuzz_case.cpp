// Fuzz target: the case-file reader. Any input must either resolve to a case or be refused
// with an InputError; anything else (a crash, another exception, a sanitizer report) is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "talus/core/error.hpp"
#include "talus/config/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)talus::config::parse_case(text, "fuzz.toml");
  } catch (const talus::core::InputError&) {
  }
  return 0;
}
