#include "reports/gnuplot.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace dasr {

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
  // gnuplot's own messages go to a temporary file, read back on failure.
  char log_path[] = "/tmp/dasr_gnuplot_XXXXXX";
  const int log_fd = mkstemp(log_path);
  if (log_fd < 0) throw std::runtime_error("gnuplot: cannot create a temporary file");
  close(log_fd);
  const std::string command = std::string("gnuplot 2>") + log_path;  // fixed text: only our temp path
  FILE* pipe = popen(command.c_str(), "w");
  if (pipe == nullptr) throw std::runtime_error("gnuplot: cannot start it (install gnuplot-nox)");
  // A gnuplot that is missing or fails early closes the pipe: a write error then, not SIGPIPE.
  struct sigaction ignore {}, before {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &before);
  const std::size_t written = std::fwrite(script.data(), 1, script.size(), pipe);
  const int status = pclose(pipe);
  sigaction(SIGPIPE, &before, nullptr);
  std::ifstream log(log_path);
  std::stringstream messages;
  messages << log.rdbuf();
  std::filesystem::remove(log_path);
  if (status != 0 || written != script.size()) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(code) +
                             (code == 127 ? ": not installed? apt-get install gnuplot-nox" : "") + "): " + messages.str());
  }
}

}  // namespace dasr
