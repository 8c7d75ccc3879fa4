#pragma once
// Results files appear complete or not at all: they are written beside their final name and
// renamed into place when complete. Writes go straight to a file descriptor through a buffer of
// our own, so that a failed one keeps the system's reason (No space left on device, File too
// large) for the error.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>

namespace talus::io {

// An output buffer onto a file descriptor; the first failed write's errno is kept.
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd);
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override;
  int sync() override;

 private:
  bool drain();
  int fd_;
  int error_ = 0;
  char data_[1 << 16];
};

class AtomicFile {
 public:
  // open = false leaves the file alone until resume_at (a run resumed from a checkpoint).
  explicit AtomicFile(std::filesystem::path path, bool open = true);
  // An uncommitted file is removed, unless a checkpoint holds a length of it (flush_position,
  // resume_at): then its part file stays for a resumed run to continue.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, closes and renames into place; throws WriteError when the write failed.
  void commit();

  // Flushes and returns the length written so far (for a checkpoint).
  std::uint64_t flush_position();
  // Continues a file an earlier, stopped run was writing, cut back to `length` (what it held
  // at the checkpoint): the partial file, or the final one a clean stop committed. Throws
  // when neither is there or it is shorter than `length`.
  void resume_at(std::uint64_t length);

 private:
  void open_part(int flags);
  void flush_or_throw();
  void close_fd();

  std::filesystem::path path_;
  std::filesystem::path part_;
  int fd_ = -1;
  std::unique_ptr<FdBuffer> buffer_;
  std::ostream out_{nullptr};
  bool opened_ = false;  // by this object: it is this object's to remove
  bool committed_ = false;
  bool resumable_ = false;
};

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace talus::io
