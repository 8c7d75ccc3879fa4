#pragma once
// Results files appear complete or not at all: they are written beside their final name and
// renamed into place when complete.

#include <filesystem>
#include <fstream>
#include <string>

namespace talus::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();  // an uncommitted file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // Flushes, closes and renames into place; throws when the write failed.
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path part_;
  std::ofstream out_;
  bool committed_ = false;
};

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace talus::io
