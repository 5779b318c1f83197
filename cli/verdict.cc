#include "cli/verdict.h"

#include <stdlib.h>

#include <filesystem>

#include "analysis/verdict.h"
#include "campaign/ledger.h"
#include "cli/junit.h"
#include "common/input_error.h"
#include "scenario/series_csv.h"

namespace dasr {

VerdictSummary JudgeCampaignRun(const Campaign& campaign, const std::string& dir, const std::string& junit,
                                const std::string& program) {
  VerdictSummary summary;
  if (campaign.verdict.empty() && junit.empty()) return summary;
  const Ledger ledger(dir);
  const std::vector<Ledger::Row> rows = ledger.Rows();
  const std::vector<analysis::CriterionVerdict> verdicts = analysis::JudgeVerdict(campaign, rows);
  for (const analysis::CriterionVerdict& v : verdicts) summary.lines.push_back(v.Brief());
  summary.exit_code = analysis::VerdictExitCode(verdicts);
  if (!junit.empty()) {
    WriteFileAtomically(junit, CampaignJunitXml(campaign, ledger, rows, verdicts, program));
    summary.lines.push_back("junit: " + junit);
  }
  return summary;
}

std::string NewCheckFolder() {
  std::string path = (std::filesystem::temp_directory_path() / "dasr_check_XXXXXX").string();
  if (mkdtemp(path.data()) == nullptr) throw InputError(path + ": cannot make a temporary folder for dasr check");
  return path;
}

}  // namespace dasr
