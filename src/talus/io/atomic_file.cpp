#include "talus/io/atomic_file.hpp"

#include <stdexcept>

namespace talus::io {

AtomicFile::AtomicFile(std::filesystem::path path, bool open)
    : path_(std::move(path)), part_(path_.string() + ".part") {
  if (!open) return;
  out_.open(part_, std::ios::binary);
  if (!out_) throw std::runtime_error("cannot write " + part_.string());
  opened_ = true;
}

std::uint64_t AtomicFile::flush_position() {
  out_.flush();
  if (!out_) throw std::runtime_error("writing " + part_.string() + " failed");
  return static_cast<std::uint64_t>(out_.tellp());
}

void AtomicFile::resume_at(std::uint64_t length) {
  if (out_.is_open()) out_.close();
  namespace fs = std::filesystem;
  if (!fs::exists(part_) && fs::exists(path_)) fs::rename(path_, part_);
  if (!fs::exists(part_))
    throw std::runtime_error("cannot resume " + path_.string() + ": neither it nor " +
                             part_.string() + " is there");
  if (fs::file_size(part_) < length)
    throw std::runtime_error("cannot resume " + part_.string() +
                             ": shorter than at the checkpoint");
  fs::resize_file(part_, length);
  out_.open(part_, std::ios::binary | std::ios::in | std::ios::out);
  out_.seekp(0, std::ios::end);
  if (!out_) throw std::runtime_error("cannot write " + part_.string());
  opened_ = true;
  committed_ = false;
}

AtomicFile::~AtomicFile() {
  if (opened_ && !committed_) {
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
