#include "talus/io/atomic_file.hpp"

#include <stdexcept>

namespace talus::io {

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), part_(path_.string() + ".part"), out_(part_, std::ios::binary) {
  if (!out_) throw std::runtime_error("cannot write " + part_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(part_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("writing " + part_.string() + " failed");
  out_.close();
  std::filesystem::rename(part_, path_);
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

}  // namespace talus::io
