#pragma once
// A file that could not be written (a full or read-only disk, a file-size limit): the disk's
// fault, not the input's, and never a reason to call a checkpoint unreadable.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace talus::io {

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "writing FILE failed: REASON", the reason from errno (what the failed call set).
inline WriteError write_failed(const std::filesystem::path& file, int err = errno) {
  return WriteError("writing " + file.string() +
                    " failed: " + (err != 0 ? std::strerror(err) : "unknown error"));
}

}  // namespace talus::io
