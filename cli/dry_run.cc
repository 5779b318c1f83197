#include "cli/dry_run.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <vector>

#include "analysis/statistics.h"
#include "campaign/sampling_design.h"

namespace dasr {

std::string FormatDryRun(const Campaign& c) {
  std::string out = fmt::format("campaign {}: {} trials of scenario {}, seed {}, design {} (nothing is run)\n", c.name, c.trials,
                                c.base.name, c.seed, ToString(c.design->kind()));
  out += c.inputs.Describe();
  for (const Criterion& v : c.verdict) {
    const std::int64_t needed = analysis::TrialsNeeded(v.at_least, v.confidence);
    out += fmt::format("verdict: {} in >= {:g}% of trials at {:g}% confidence (provable with no failure once {} trials ran{})\n",
                       v.requirement ? v.text : "all (the trial passes)", 100 * v.at_least, 100 * v.confidence, needed,
                       needed > c.trials ? fmt::format(": more than this campaign's {}", c.trials) : "");
  }
  Eigen::VectorXd u;
  c.design->Point(0, &u);
  TrialEdit edit(c.base);
  const std::vector<AppliedValue> values = c.inputs.Apply(u, &edit);
  out += fmt::format("trial 0: u = {}\n", UJson(u));
  for (std::size_t slot = 0; slot < values.size(); ++slot) {
    const char* unit = "";
    for (const Input& in : c.inputs.inputs()) {
      if (in.slot == static_cast<int>(slot)) unit = in.unit();
    }
    const Eigen::VectorXd& v = values[slot].value;
    const std::string shown = v.size() == 1 ? fmt::format("{:.6g}", v[0])
                                            : fmt::format("[{:.6g}]", fmt::join(std::vector<double>(v.data(), v.data() + v.size()), ", "));
    out += fmt::format("  {} = {}{}{}\n", values[slot].parameter, shown, *unit ? " " : "", unit);
  }
  return out;
}

}  // namespace dasr
