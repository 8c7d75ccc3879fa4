#pragma once
// Checkpoint files: a versioned, checksummed container around an archive of the run's state.
//
//   bytes 0-7   "TALUSCKP"
//   bytes 8-11  format version (little-endian uint32)
//   bytes 12-15 CRC-32 (zlib) of everything after byte 15
//   then        the run's step (uint64), the case fingerprint (string), the state (string), in
//               core::ArchiveWriter encoding
//
// Written beside the final name, flushed to disk (fsync) and renamed, so that a run killed
// at any moment leaves every checkpoint complete or absent. The newest `keep` are kept.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus::io {

inline constexpr std::uint32_t kCheckpointVersion = 13;

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  std::filesystem::path file;
  std::uint64_t step = 0;
  std::string fingerprint;
  std::string state;
};

// Writes dir/ckpt-<step>.tck atomically and removes all but the newest `keep` there. Throws
// WriteError (io/write_error.hpp) when the disk refuses it, leaving no part file and the
// checkpoints there untouched.
std::filesystem::path write_checkpoint(const std::filesystem::path& dir, std::uint64_t step,
                                       const std::string& fingerprint, const std::string& state,
                                       int keep);

// The container's bytes (what write_checkpoint writes), and their inverse: parse throws
// CheckpointError naming what is wrong (magic, version, checksum, truncation, fingerprint).
std::string encode_checkpoint(std::uint64_t step, const std::string& fingerprint,
                              const std::string& state);
Checkpoint decode_checkpoint(const std::string& bytes, const std::string& expected_fingerprint);
Checkpoint read_checkpoint(const std::filesystem::path& file,
                           const std::string& expected_fingerprint);

// The checkpoints in dir, newest (highest step) first.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir);

// A fingerprint (hex FNV-1a 64) of a text: the resolved case, so that a checkpoint is never
// resumed by a different case.
std::string fingerprint_of(const std::string& text);

}  // namespace talus::io
