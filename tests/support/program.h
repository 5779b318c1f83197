#pragma once

// Running the dasr program (or any command) from a test, as a user would.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

namespace dasr::testing {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs `command` through /bin/sh; its stdout and stderr together.
inline Result RunCommand(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::string output;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

#ifdef DASR_BINARY
/// The dasr program under test with `args` (already shell-quoted where needed).
inline Result Dasr(const std::string& args) { return RunCommand(std::string(DASR_BINARY) + " " + args); }

/// Starts `dasr ARGS...` in the background with its output discarded; returns its pid (-1 if fork
/// failed), for a test that kills it or waits for it.
inline pid_t StartDasr(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    std::vector<char*> argv{const_cast<char*>(DASR_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DASR_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}
#endif

/// An empty path under the temporary directory, named for the test and for the test program's own
/// path, so that suites of different builds (test, asan, tsan, other worktrees) running at the same
/// time on one machine never share a folder.
inline std::filesystem::path TempDir(const std::string& name) {
  static const std::string build = [] {
    std::error_code error;
    const std::string exe = std::filesystem::read_symlink("/proc/self/exe", error).string();
    return std::to_string(std::hash<std::string>{}(exe) % 1000000007);
  }();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("dasr_test_" + build + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

#ifdef DASR_SOURCE_DIR
/// The path of the test campaign `name` (tests/data/campaigns/<name>.toml).
inline std::string TestCampaign(const std::string& name) {
  return std::string(DASR_SOURCE_DIR) + "/tests/data/campaigns/" + name + ".toml";
}

/// The campaign the kill-and-resume tests run: the shipped default (64 trials of the 20-s S1), or,
/// in a sanitizer build, where a trial is about 30 times slower, the same 64 trials over the first half
/// second of S1, so that those tests keep their meaning within minutes.
inline std::string KillableCampaign() {
#ifdef DASR_SANITIZED
  return TestCampaign("default_short");
#else
  return "default";
#endif
}

/// Its text with its scenario (short_S1.toml, or another file of tests/data) named by absolute
/// path, so that it can be written anywhere.
inline std::string TestCampaignText(const std::string& name, const std::string& scenario = "short_S1.toml") {
  std::string text = ReadAll(TestCampaign(name));
  const std::string relative = "\"../short_S1.toml\"";
  text.replace(text.find(relative), relative.size(), "\"" + std::string(DASR_SOURCE_DIR) + "/tests/data/" + scenario + "\"");
  return text;
}
#endif

}  // namespace dasr::testing
