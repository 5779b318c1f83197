#include "cli/falsify_command.h"

#include <cstdio>

#include "campaign/campaign.h"
#include "campaign/run_falsify.h"
#include "common/input_error.h"
#include "reports/campaign_report.h"

namespace dasr {

int FalsifyCommand(const FalsifyArgs& args, const Campaign& campaign, bool root, const FalsifyRunner& runner) {
  FalsifyRun run;
  run.falsify = campaign.falsify;
  Falsify& f = run.falsify;
  if (!args.requirement.empty()) {
    f.requirement = -1;
    for (std::size_t k = 0; k < campaign.requirements.size(); ++k) {
      if (campaign.requirements[k].text == args.requirement) f.requirement = static_cast<int>(k);
    }
    if (f.requirement < 0) {
      throw InputError("--requirement '" + args.requirement + "': not one of " + campaign.source + "'s requirements (write it the same way)");
    }
  }
  if (args.budget > 0) f.search.budget = args.budget;
  if (!args.method.empty()) {
    f.search.method = MethodNamed(args.method);  // CLI11 has checked the name
  }
  if (args.seed >= 0) f.search.seed = static_cast<std::uint64_t>(args.seed);
  if (args.population > 0) f.search.population = args.population;
  if (args.sigma_bound > 0.0) f.sigma_bound = args.sigma_bound;
  if (args.keep_going) f.search.stop_at_violation = false;
  run.run.threads = args.threads;
  run.run.out_dir = args.out.empty() ? "runs/" + campaign.name + "-falsify" : args.out;
  run.run.fresh = args.fresh;
  run.run.progress = root;
  const Campaign searched = SearchedCampaign(campaign, f);
  if (root) std::printf("falsify %s: \"%s\" by %s, at most %lld evaluations -> %s\n%s", campaign.name.c_str(),
              campaign.requirements[static_cast<std::size_t>(f.requirement)].text.c_str(), ToString(f.search.method),
              static_cast<long long>(f.search.budget), run.run.out_dir.c_str(),
              f.search.method == FalsifyOptions::Method::kRandom ? "  each input drawn from its own law\n"
                                                                 : SearchBox(campaign.inputs, f.sigma_bound).Describe(campaign.inputs).c_str());
  std::fflush(stdout);
  const FalsifySummary summary = runner(searched, run);
  if (root) std::printf("%s\n%s", summary.rows.Brief().c_str(), FalsifyReport(searched, f, summary, run.run.out_dir, args.program).c_str());
  if (root && args.report && summary.search.evaluations > 0) {
    std::fflush(stdout);
    ReportOptions options;
    options.program = args.program;
    const ReportSummary report = WriteCampaignReport(run.run.out_dir, options);
    std::printf("report: %s\n", report.html.c_str());
  }
  if (summary.search.status == "incomplete") return 3;
  return summary.search.first_violation >= 0 ? 1 : 0;
}

}  // namespace dasr
