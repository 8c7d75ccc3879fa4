#pragma once
// An exclusive lock on an output folder, so that two runs never write into one at once: an
// flock on the file .talus.lock inside it, which holds the owner's process id for the message
// the second run gets. The kernel drops the lock when its process ends, however it ends
// (SIGKILL included), so a stale lock file never blocks a later run.

#include <filesystem>

namespace talus::io {

class FolderLock {
 public:
  // Creates the folder if needed and takes the lock; throws core::InputError naming the
  // folder and the process that holds it when another does.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static constexpr const char* kFileName = ".talus.lock";

 private:
  int fd_ = -1;
};

}  // namespace talus::io
