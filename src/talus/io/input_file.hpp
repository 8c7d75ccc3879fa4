#pragma once
// Input files are read whole, so anything that is not a regular file (a FIFO, a device, a
// directory) is refused before it is opened: reading it could block for ever or never end.

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "talus/core/error.hpp"

namespace talus::io {

// Throws an InputError naming `key` (empty for the case file itself) when `path` exists and
// is not a regular file; a missing file is left to the opening, which names it.
inline void require_regular_file(const std::string& path, const std::string& key) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status) || std::filesystem::is_regular_file(status)) return;
  throw core::InputError(key, 0,
                         fmt::format("{}{}: not a regular file (a directory, FIFO or device); "
                                     "give a file",
                                     key.empty() ? "" : key + " = ", path));
}

}  // namespace talus::io
