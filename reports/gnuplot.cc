#include "reports/gnuplot.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace dasr {
namespace {

// A new empty file in /tmp (mkstemp), removed when this goes out of scope.
class TemporaryFile {
 public:
  TemporaryFile() {
    const int fd = mkstemp(path_);
    if (fd < 0) throw std::runtime_error("gnuplot: cannot create a temporary file");
    close(fd);
  }
  ~TemporaryFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const char* path() const { return path_; }

 private:
  char path_[32] = "/tmp/dasr_gnuplot_XXXXXX";
};

// Starts gnuplot on the script file, without a shell: standard input /dev/null, standard error to
// `log`. Returns its wait status, or -1 with errno set if it could not be started.
int SpawnGnuplot(const char* script, const char* log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log, O_WRONLY | O_TRUNC, 0600);
  char name[] = "gnuplot";
  std::string script_path = script;
  char* argv[] = {name, script_path.data(), nullptr};
  pid_t pid = 0;
  const int error = posix_spawnp(&pid, name, &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return errno = error, -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

}  // namespace

std::string GnuplotQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "'";
}

void RunGnuplot(const std::string& script) {
  // The script goes to a file that gnuplot is given by name, not to a pipe on its standard input:
  // gnuplot reads a pipe one byte per read() (2.8 million system calls, 7 s of a 10,000-trial
  // report), a file in blocks. Its own messages go to a second file, read back on failure.
  const TemporaryFile script_file, log_file;
  {
    std::ofstream out(script_file.path(), std::ios::binary);
    out.write(script.data(), static_cast<std::streamsize>(script.size()));
    if (!out.flush()) throw std::runtime_error(std::string("gnuplot: cannot write its script to ") + script_file.path());
  }
  const int status = SpawnGnuplot(script_file.path(), log_file.path());
  if (status < 0) {
    throw std::runtime_error(std::string("gnuplot: cannot start it (") + std::strerror(errno) +
                             (errno == ENOENT ? ": not installed? apt-get install gnuplot-nox" : "") + ")");
  }
  if (status != 0) {
    std::ifstream log(log_file.path());
    std::stringstream messages;
    messages << log.rdbuf();
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(code) +
                             (code == 127 ? ": not installed? apt-get install gnuplot-nox" : "") + "): " + messages.str());
  }
}

}  // namespace dasr
