#pragma once

#include <string>

namespace dasr {

/// The one writer of a campaign folder (dasr run, dasr merge): an exclusive flock(2) on DIR/.dasr.lock,
/// which holds the writer's pid and command. Released when the object is destroyed or the process ends
/// in any way (kill -9 too), so a killed run never leaves a stale lock. Readers (stats, export,
/// report) take no lock: the database's WAL mode lets them read while a run writes.
class FolderLock {
 public:
  static constexpr const char* kFileName = ".dasr.lock";

  /// Creates DIR if missing and locks it for `command` ("run", "merge"); InputError "another dasr
  /// run (pid N) is writing DIR" if another process holds the lock.
  FolderLock(const std::string& dir, const std::string& command);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace dasr
