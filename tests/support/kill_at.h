#pragma once

// Killing a running dasr with SIGKILL once its ledger holds a given number of rows: what the
// kill-and-resume tests of the search and of subset simulation share.

#include <SQLiteCpp/SQLiteCpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "campaign/ledger.h"
#include "support/program.h"

namespace dasr::testing {

/// The rows of DIR's ledger as another process commits them (0 before it exists).
inline int LedgerRows(const std::filesystem::path& dir) {
  try {
    SQLite::Database db((dir / Ledger::kFileName).string(), SQLite::OPEN_READONLY);
    db.setBusyTimeout(1000);
    return db.execAndGet("SELECT COUNT(*) FROM trials").getInt();
  } catch (const SQLite::Exception&) {
    return 0;
  }
}

/// Starts `dasr ARGS...` writing to DIR, kills it with SIGKILL once DIR holds `moment` rows (or after
/// a minute), waits for it and prints where it was killed. False if it finished before the kill.
inline bool KillAtRows(const std::vector<std::string>& args, const std::filesystem::path& dir, int moment) {
  const pid_t pid = StartDasr(args);
  if (pid < 0) return false;
  for (int i = 0; i < 3000 && LedgerRows(dir) < moment; ++i) usleep(20000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::printf("measured: killed at %d rows (aimed at %d)\n", LedgerRows(dir), moment);
  return WIFSIGNALED(status);
}

}  // namespace dasr::testing
