#pragma once
// Results files appear complete or not at all: they are written beside their final name and
// renamed into place when complete.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace talus::io {

class AtomicFile {
 public:
  // open = false leaves the file alone until resume_at (a run resumed from a checkpoint).
  explicit AtomicFile(std::filesystem::path path, bool open = true);
  ~AtomicFile();  // an uncommitted file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, closes and renames into place; throws when the write failed.
  void commit();

  // Flushes and returns the length written so far (for a checkpoint).
  std::uint64_t flush_position();
  // Continues a file an earlier, stopped run was writing, cut back to `length` (what it held
  // at the checkpoint): the partial file, or the final one a clean stop committed. Throws
  // when neither is there or it is shorter than `length`.
  void resume_at(std::uint64_t length);

 private:
  std::filesystem::path path_;
  std::filesystem::path part_;
  std::ofstream out_;
  bool committed_ = false;
  bool opened_ = false;
};

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace talus::io
