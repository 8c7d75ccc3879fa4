#include "talus/io/folder_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "talus/core/error.hpp"
#include "talus/io/write_error.hpp"

namespace talus::io {

FolderLock::FolderLock(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / kFileName;
  // Close-on-exec: a child (the figure script) must not keep the lock past the run.
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw write_failed(file);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw write_failed(file, err);
    const std::string owner = n > 0 ? fmt::format("process {}", std::string(pid, n)) : "a process";
    throw core::InputError(
        "--out", 0,
        fmt::format("{} is in use: another talus run ({}) is writing into it; wait for it to "
                    "end, or give another --out",
                    dir.string(), owner));
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw write_failed(file, err);
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing drops the lock
}

}  // namespace talus::io
