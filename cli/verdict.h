#pragma once

#include <string>
#include <vector>

#include "campaign/campaign.h"

namespace dasr {

/// What `dasr run` says of a finished campaign's `[verdict]`: one line per criterion, and its exit
/// code (0: every criterion proved, or none stated; 1: one refuted or not proved).
struct VerdictSummary {
  std::vector<std::string> lines;
  int exit_code = 0;
};

/// Judges `campaign.verdict` over the rows of the ledger in `dir` (analysis::JudgeVerdict) and, if
/// `junit` is not empty, writes that JUnit XML file atomically (CampaignJunitXml, replay commands
/// calling `program`). Throws InputError if the file cannot be written.
VerdictSummary JudgeCampaignRun(const Campaign& campaign, const std::string& dir, const std::string& junit,
                                const std::string& program);

/// A new, empty folder under the temporary directory for `dasr check` (mkdtemp, dasr_check_XXXXXX).
std::string NewCheckFolder();

}  // namespace dasr
