#include "talus/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

#include "talus/io/write_error.hpp"

namespace talus::io {

FdBuffer::FdBuffer(int fd) : fd_(fd) { setp(data_, data_ + sizeof data_); }

bool FdBuffer::drain() {
  const char* p = pbase();
  while (p < pptr()) {
    const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (error_ == 0) error_ = n < 0 ? errno : EIO;
      return false;
    }
    p += n;
  }
  setp(data_, data_ + sizeof data_);
  return true;
}

FdBuffer::int_type FdBuffer::overflow(int_type c) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

int FdBuffer::sync() { return drain() ? 0 : -1; }

AtomicFile::AtomicFile(std::filesystem::path path, bool open)
    : path_(std::move(path)), part_(path_.string() + ".part") {
  if (open) open_part(O_TRUNC);
}

void AtomicFile::open_part(int flags) {
  fd_ = ::open(part_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | flags, 0644);
  if (fd_ < 0) throw write_failed(part_);
  opened_ = true;
  buffer_ = std::make_unique<FdBuffer>(fd_);
  out_.rdbuf(buffer_.get());
  out_.clear();
}

void AtomicFile::flush_or_throw() {
  out_.flush();
  if (!out_) throw write_failed(part_, buffer_->error());
}

void AtomicFile::close_fd() {
  if (fd_ < 0) return;
  out_.rdbuf(nullptr);
  ::close(fd_);
  fd_ = -1;
}

std::uint64_t AtomicFile::flush_position() {
  flush_or_throw();
  resumable_ = true;
  const off_t at = ::lseek(fd_, 0, SEEK_CUR);
  if (at < 0) throw write_failed(part_);
  return static_cast<std::uint64_t>(at);
}

void AtomicFile::resume_at(std::uint64_t length) {
  close_fd();
  namespace fs = std::filesystem;
  if (!fs::exists(part_) && fs::exists(path_)) fs::rename(path_, part_);
  if (!fs::exists(part_))
    throw std::runtime_error("cannot resume " + path_.string() + ": neither it nor " +
                             part_.string() + " is there");
  if (fs::file_size(part_) < length)
    throw std::runtime_error("cannot resume " + part_.string() +
                             ": shorter than at the checkpoint");
  fs::resize_file(part_, length);
  open_part(O_APPEND);
  committed_ = false;
  resumable_ = true;
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  close_fd();
  if (!opened_ || resumable_) return;
  std::error_code ec;
  std::filesystem::remove(part_, ec);
}

void AtomicFile::commit() {
  flush_or_throw();
  if (::close(fd_) != 0) {
    const int err = errno;
    fd_ = -1;
    out_.rdbuf(nullptr);
    throw write_failed(part_, err);
  }
  fd_ = -1;
  out_.rdbuf(nullptr);
  std::filesystem::rename(part_, path_);
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

}  // namespace talus::io
