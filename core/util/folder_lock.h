// One writer per output folder: an advisory lock on DIR/.fowtccd.lock.
//
// Acquire(dir) opens (creating) the lock file and takes flock(LOCK_EX |
// LOCK_NB) on it, then writes the holder's pid into it. The kernel drops
// the lock when the holder's descriptor closes: at destruction, at exit, and
// on kill -9, so a killed run never leaves the folder locked (a stale file
// with an old pid is harmless). A second run on a locked folder does not
// wait: it gets an InputError naming the folder and the holder's pid.
// flock locks are per open file description and work between processes of
// one host; on NFS they may not (the results store already needs a local
// disk: docs/store-format.md).
#ifndef FOWTCCD_CORE_UTIL_FOLDER_LOCK_H_
#define FOWTCCD_CORE_UTIL_FOLDER_LOCK_H_

#include <string>

namespace fowtccd {

class FolderLock {
 public:
  static constexpr const char* kFileName = ".fowtccd.lock";

  // Takes the lock of the existing folder `dir`; InputError if another
  // process holds it ("DIR is in use by another fowtccd run (pid N)") or the
  // lock file cannot be created.
  [[nodiscard]] static FolderLock Acquire(const std::string& dir);

  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_FOLDER_LOCK_H_
