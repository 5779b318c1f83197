#include "campaign/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/input_error.h"

namespace dasr {
namespace {

// What the lock file says: "<pid> <command>", or "" if unreadable.
std::string Holder(int fd) {
  char text[128] = {};
  const ssize_t n = pread(fd, text, sizeof(text) - 1, 0);
  return n > 0 ? std::string(text, static_cast<std::size_t>(n)) : "";
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& command) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory (" + ec.message() + ")");
  const std::string path = (std::filesystem::path(dir) / kFileName).string();
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path + ": cannot open the folder's lock file (" + std::strerror(errno) + ")");
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = Holder(fd_);
    close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) throw InputError(path + ": cannot lock (" + std::strerror(error) + ")");
    const std::size_t space = holder.find(' ');
    const std::string pid = holder.substr(0, space), what = space == std::string::npos ? "run" : holder.substr(space + 1);
    throw InputError("another dasr " + what + " (pid " + (pid.empty() ? "unknown" : pid) + ") is writing " + dir +
                     ": wait for it to end, or use another --out");
  }
  const std::string holder = std::to_string(getpid()) + " " + command;
  // The note is only for a refused process's message: the lock holds without it.
  const bool noted = ftruncate(fd_, 0) == 0 && pwrite(fd_, holder.data(), holder.size(), 0) == static_cast<ssize_t>(holder.size());
  static_cast<void>(noted);
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

}  // namespace dasr
