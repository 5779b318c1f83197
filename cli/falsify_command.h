#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "campaign/run_falsify.h"

namespace dasr {

/// The command line of `dasr falsify CAMPAIGN`: each option left at its "unset" value takes the
/// campaign's [falsify] key (or its default).
struct FalsifyArgs {
  std::string campaign;
  std::string requirement;      ///< "": [falsify] requirement, or the only one
  std::int64_t budget = -1;
  std::string method;           ///< cmaes, de, random
  long long seed = -1;
  int population = 0;
  double sigma_bound = 0.0;
  bool keep_going = false;      ///< --no-stop-at-violation
  int threads = 0;
  std::string out;              ///< default: runs/<campaign name>-falsify
  bool fresh = false;
  bool report = true;           ///< write the report (DIR/report) at the end
  std::string program = "dasr"; ///< this program's path, for the replay command
};

/// How the search runs: RunFalsifyCampaign, or its MPI form.
using FalsifyRunner = std::function<FalsifySummary(const Campaign& searched, const FalsifyRun& run)>;

/// Runs the search of `campaign` (loaded from args.campaign) with `runner`; on the `root` process
/// prints a line per generation and then what it found: the counterexample's inputs beside the
/// nominal ones, its robustness and the replay command, then writes the report and prints its path
/// (unless args.report is false). Returns the exit code: 1 if it found a
/// violation, 0 if the budget was spent without one, 3 if the search is incomplete. Throws
/// InputError for bad input.
int FalsifyCommand(const FalsifyArgs& args, const Campaign& campaign, bool root, const FalsifyRunner& runner);

}  // namespace dasr
