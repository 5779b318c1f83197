// dasr — the command line (dasr::Main, cli/main.h). Each subcommand is a thin layer over the
// engine; input errors (InputError, bad command-line arguments) print one message and exit with code 2.
#include "cli/main.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <string_view>
#include <utility>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>
#include <exception>
#include <filesystem>
#include <string>

#include "analysis/early_stop.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/input_space.h"
#include "campaign/merge_shards.h"
#include "campaign/metrics.h"
#include "campaign/parameters.h"
#include "campaign/run_campaign.h"
#include "campaign/run_subset.h"
#include "campaign/trial.h"
#include "cli/dry_run.h"
#include "cli/export_command.h"
#include "cli/falsify_command.h"
#include "cli/fit_command.h"
#include "cli/list_command.h"
#include "cli/params_command.h"
#include "cluster/mpi_campaign.h"
#include "cluster/mpi_falsify.h"
#include "cluster/mpi_subset.h"
#include "cli/scenario_json.h"
#include "cli/stats_command.h"
#include "cli/verdict.h"
#include "common/input_error.h"
#include "common/version.h"
#include "reports/campaign_report.h"
#include "reports/paper_report.h"
#include "scenario/series_csv.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"
#include "robot/robot_file.h"
#include "robot/urdf_file.h"
#include "robot/summary.h"

namespace {

constexpr int kExitInputError = 2;
constexpr int kMaxThreads = 4096;

// Set when an MPI launcher started this process (mpirun -n N dasr run ...).
std::unique_ptr<dasr::cluster::MpiSession> mpi;
bool IsRoot() { return mpi == nullptr || mpi->rank() == 0; }

int PrintRobot(const std::string& path) {
  if (path.empty()) {
    const dasr::Robot robot = dasr::DefaultRobot();
    std::fputs(dasr::FormatRobotSummary(robot, dasr::kDefaultRobotSource, /*paper_column=*/true).c_str(), stdout);
  } else {
    const dasr::Robot robot = dasr::LoadRobotFile(path);
    std::fputs(dasr::FormatRobotSummary(robot, path, /*paper_column=*/false).c_str(), stdout);
  }
  return 0;
}

int ExportUrdf(const std::string& source, const std::string& output) {
  const dasr::Robot robot = source.empty() ? dasr::DefaultRobot() : dasr::LoadRobotFile(source);
  dasr::WriteRobotUrdf(robot, output);
  std::printf("wrote %s\nwrote %s\n", output.c_str(), dasr::SidecarPathOf(output).c_str());
  return 0;
}

int RunOneScenario(const std::string& path_or_name, const std::string& planner, const std::string& plant, bool json,
                   const std::string& series_path) {
  dasr::Scenario scenario = dasr::LoadScenario(path_or_name);
  if (!planner.empty() && planner != scenario.planner.name) {  // another planner: its own options at their defaults
    scenario.planner = dasr::PlannerOptions::ForName(planner, scenario.planner);
    dasr::CheckPlannerAccepts(scenario);
  }
  if (!plant.empty()) scenario.plant.model = plant == "dynamic" ? dasr::PlantModel::kDynamic : dasr::PlantModel::kKinematic;
  dasr::RunOptions options;
  options.record_series = !series_path.empty();
  if (options.record_series) dasr::DemandSeriesFits(scenario, "--series");
  const dasr::ScenarioResult result = dasr::RunScenario(scenario, options);
  if (!series_path.empty()) dasr::WriteSeriesCsv(series_path, result.series);
  if (json) {
    std::printf("%s\n", dasr::ScenarioResultJson(scenario.name, result).c_str());
  } else {
    std::printf("%s: %s\n", scenario.name.c_str(), result.Brief().c_str());
  }
  return 0;
}

struct RunArgs {
  std::string campaign = "default";
  std::string out;
  int threads = 0;
  bool fresh = false;
  bool report = true;
  bool dry_run = false;
  bool list_parameters = false;
  std::string shard;
  std::string junit;  ///< --junit FILE: the verdict and the failing trials as JUnit XML
};

// A whole number in [0, max] written in full (no sign, no spaces, nothing after it), or nullopt.
std::optional<int> WholeNumber(std::string_view text, int max) {
  int value = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < 0 || value > max) return std::nullopt;
  return value;
}

// "i/n" with 0 <= i < n, or nullopt.
std::optional<std::pair<int, int>> ParseShard(const std::string& text) {
  constexpr int kMaxShards = 1 << 20;
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::optional<int> i = WholeNumber(std::string_view(text).substr(0, slash), kMaxShards);
  const std::optional<int> n = WholeNumber(std::string_view(text).substr(slash + 1), kMaxShards);
  if (!i || !n || *i >= *n) return std::nullopt;
  return std::pair{*i, *n};
}

// --threads: a whole number from 1 to kMaxThreads, said plainly otherwise.
CLI::Validator ThreadsValidator() {
  return CLI::Validator(
      [](const std::string& text) {
        return WholeNumber(text, kMaxThreads).value_or(0) >= 1
                   ? std::string()
                   : "expected a whole number of threads from 1 to " + std::to_string(kMaxThreads) + " (got " + text + ")";
      },
      "N");
}

// What dasr run and dasr check share: CAMPAIGN, --out, --threads, --no-report, --junit.
void AddCampaignRunOptions(CLI::App* command, const std::string& campaign_help, const std::string& out_help, RunArgs* args) {
  command->add_option("CAMPAIGN", args->campaign, campaign_help)->capture_default_str();
  command->add_option("--out", args->out, out_help);
  command->add_option("--threads", args->threads, "worker threads (default: every core)")->check(ThreadsValidator());
  command->add_flag("!--no-report", args->report, "do not write the report (DIR/report) at the end");
  command->add_option("--junit", args->junit, "write the [verdict] and every failing trial as a JUnit XML file");
}

// This program's own path, so that the report's replay commands can be pasted anywhere.
std::string ProgramPath() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("dasr") : self.string();
}

int WriteReport(const std::string& dir, const std::string& out, double confidence) {
  dasr::ReportOptions options;
  options.out_dir = out;
  options.confidence = confidence;
  options.program = ProgramPath();
  const dasr::ReportSummary report = dasr::WriteCampaignReport(dir, options);
  std::printf("report: %s\nsummary: %s (%zu figures in %s)\n", report.html.c_str(), report.markdown.c_str(),
              report.figures.size(), std::filesystem::path(report.html).parent_path().append("figures").c_str());
  return 0;
}

// dasr run of a subset campaign: its levels, the rows' totals and the estimate (dasr stats prints it again).
int RunSubsetCommand(const dasr::Campaign& campaign, const RunArgs& args, dasr::CampaignRunOptions options) {
  if (!args.shard.empty()) throw dasr::InputError("--shard " + args.shard + ": a subset campaign's levels depend on each other: run it whole");
  if (!args.junit.empty()) throw dasr::InputError("--junit judges a [verdict], which a subset campaign has none of");
  options.threads = args.threads;
  options.fresh = args.fresh;
  options.progress = IsRoot();
  const bool distributed = mpi != nullptr && mpi->size() > 1;
  if (IsRoot()) {
    std::printf("campaign %s: subset simulation of scenario %s, at most %lld trials, seed %llu -> %s%s\n", campaign.name.c_str(),
                campaign.base.name.c_str(), static_cast<long long>(campaign.trials), static_cast<unsigned long long>(campaign.seed),
                options.out_dir.c_str(), distributed ? (" on " + std::to_string(mpi->size()) + " MPI ranks").c_str() : "");
    std::fflush(stdout);
  }
  const dasr::SubsetCampaignSummary summary =
      distributed ? dasr::cluster::RunSubsetCampaignMpi(campaign, options, *mpi) : dasr::RunSubsetCampaign(campaign, options);
  if (!IsRoot()) return summary.estimate.status == "incomplete" ? 1 : 0;
  std::printf("%s\n%s", summary.run.Brief().c_str(), dasr::SubsetReport(campaign, summary.estimate, options.out_dir, summary.importance).c_str());
  if (args.report) {
    std::fflush(stdout);
    WriteReport(options.out_dir, "", 0.9);
  }
  return summary.estimate.status == "incomplete" ? 1 : 0;
}

int RunCampaignCommand(const RunArgs& args) {
  if (args.list_parameters) {
    if (IsRoot()) std::fputs(dasr::FormatParameters(dasr::LoadScenario("S1")).c_str(), stdout);
    return 0;
  }
  const std::optional<std::pair<int, int>> shard = args.shard.empty() ? std::pair{0, 1} : ParseShard(args.shard);
  if (!shard) throw dasr::InputError("--shard " + args.shard + ": expected i/n, two whole numbers with 0 <= i < n (as in 0/4)");
  if (shard->second > 1 && !args.junit.empty()) {
    throw dasr::InputError("--junit judges a whole campaign, not a shard (--shard " + args.shard + ")");
  }
  if (args.dry_run) {
    if (IsRoot()) std::fputs(dasr::FormatDryRun(dasr::LoadCampaign(args.campaign)).c_str(), stdout);
    return 0;
  }
  const bool distributed = mpi != nullptr && mpi->size() > 1;
  // Every input checked before any file is made; under MPI only rank 0 reads the files.
  const dasr::Campaign campaign =
      distributed ? dasr::cluster::LoadCampaignEverywhere(args.campaign, *mpi) : dasr::LoadCampaign(args.campaign);
  dasr::CampaignRunOptions options;
  options.out_dir = args.out.empty() ? "runs/" + campaign.name : args.out;
  if (campaign.estimator.Rare()) return RunSubsetCommand(campaign, args, options);
  options.threads = args.threads;
  options.fresh = args.fresh;
  options.stop_rule = dasr::analysis::MakeEarlyStopRule;
  options.shard_index = shard->first;
  options.shard_count = shard->second;
  if (IsRoot()) {
    std::printf("campaign %s: %lld trials of scenario %s, seed %llu -> %s%s\n", campaign.name.c_str(),
                static_cast<long long>(campaign.trials), campaign.base.name.c_str(),
                static_cast<unsigned long long>(campaign.seed), options.out_dir.c_str(),
                distributed ? (" on " + std::to_string(mpi->size()) + " MPI ranks").c_str() : "");
    std::fflush(stdout);
  }
  options.progress = IsRoot();
  const dasr::CampaignSummary summary =
      distributed ? dasr::cluster::RunCampaignMpi(campaign, options, *mpi) : dasr::RunCampaign(campaign, options);
  // Rank 0 judges the [verdict] (a shard judges nothing); under MPI every rank exits with its code.
  dasr::VerdictSummary verdict;
  const auto judge = [&] {
    verdict = dasr::JudgeCampaignRun(campaign, options.out_dir, args.junit, ProgramPath());
    return verdict.exit_code;
  };
  const int code = options.shard_count > 1 ? 0 : distributed ? dasr::cluster::DecideOnRoot(judge, *mpi) : judge();
  if (!IsRoot()) return code;
  std::printf("%s\n", summary.Brief().c_str());
  if (options.shard_count > 1) {
    std::printf("(a shard: join the shards with dasr merge, then write the report with dasr report)\n");
  } else if (args.report) {
    std::fflush(stdout);
    WriteReport(options.out_dir, "", 0.9);
  }
  for (const std::string& line : verdict.lines) std::printf("%s\n", line.c_str());
  return code;
}

// dasr falsify, in one process or collectively over MPI ranks.
int FalsifyCampaign(dasr::FalsifyArgs args) {
  args.program = ProgramPath();
  const bool distributed = mpi != nullptr && mpi->size() > 1;
  const dasr::Campaign campaign =
      distributed ? dasr::cluster::LoadCampaignEverywhere(args.campaign, *mpi) : dasr::LoadCampaign(args.campaign);
  const dasr::FalsifyRunner runner = [distributed](const dasr::Campaign& searched, const dasr::FalsifyRun& run) {
    return distributed ? dasr::cluster::RunFalsifyCampaignMpi(searched, run, *mpi) : dasr::RunFalsifyCampaign(searched, run);
  };
  const int code = dasr::FalsifyCommand(args, campaign, IsRoot(), runner);
  return code;
}

int ReplayCommand(const std::string& dir, long long trial, const std::string& output) {
  const dasr::Ledger ledger(dir);
  const dasr::Campaign campaign = dasr::StoredCampaign(ledger);
  const std::optional<dasr::Ledger::Row> stored = ledger.StoredRow(trial);
  if (!stored && (trial < 0 || trial >= campaign.trials)) {
    throw dasr::InputError("TRIAL " + std::to_string(trial) + ": the campaign has trials 0 to " + std::to_string(campaign.trials - 1));
  }
  // A recorded trial reruns from its stored point u of the input space, whichever sampler chose it.
  dasr::DemandSeriesFits(campaign.base, "dasr replay");
  dasr::TrialRecord record;
  if (stored) {
    record = dasr::EvaluateTrial(campaign, dasr::ParseU(stored->u), /*record_series=*/true);
    record.index = trial;
  } else {
    record = dasr::RunTrial(campaign, trial, /*record_series=*/true);
  }
  const std::string path = output.empty() ? dir + "/replay_trial_" + std::to_string(trial) + ".csv" : output;
  dasr::WriteSeriesCsv(path, record.series);
  std::printf("trial %lld: %s%s%s\nu %s\ninputs %s\nwrote %s\n", trial, dasr::ToString(record.outcome),
              record.detail.empty() ? "" : ": ", record.detail.c_str(), dasr::UJson(record.u).c_str(),
              record.inputs_json.c_str(), path.c_str());
  if (!stored) {
    std::printf("(trial %lld is not in the ledger yet: nothing to compare)\n", trial);
    return 0;
  }
  const dasr::Ledger::Row now = dasr::Ledger::RowOf(record);
  int differences = 0;
  for (std::size_t i = 0; i < now.metrics.size(); ++i) {
    const double x = now.metrics[i], then = stored->metrics[i];
    const bool same = std::isfinite(x) ? x == then : std::isnan(then);  // NULL holds non-finite
    if (!same) {
      std::printf("differs: %s stored %.17g, replayed %.17g\n", dasr::NumericMetrics()[i].name, then, x);
      ++differences;
    }
  }
  if (now.outcome != stored->outcome || now.inputs != stored->inputs || now.u != stored->u) ++differences;
  if (!stored->margins.empty() && now.margins != stored->margins) {
    std::printf("differs: margins stored %s, replayed %s\n", stored->margins.c_str(), now.margins.c_str());
    ++differences;
  }
  std::printf(differences == 0 ? "bit-for-bit identical to the stored row\n" : "%d differences from the stored row\n", differences);
  return differences == 0 ? 0 : 1;
}

int MergeCommand(const std::string& out, const std::vector<std::string>& shards) {
  const dasr::MergeSummary merged = dasr::MergeShards(out, shards);
  for (std::size_t i = 0; i < shards.size(); ++i) {
    std::printf("merged %s: %lld trials added\n", shards[i].c_str(), static_cast<long long>(merged.added[i]));
  }
  std::printf("%s: %lld of %lld trials\n", merged.path.c_str(), static_cast<long long>(merged.recorded),
              static_cast<long long>(merged.trials));
  return 0;
}

int WritePaper(const std::string& outdir) {
  const dasr::PaperReport report = dasr::WritePaperReport(outdir);
  std::printf("%s\n", report.table_markdown.c_str());
  for (const std::string& file : report.files) std::printf("wrote %s\n", file.c_str());
  return 0;
}

// The message for a first argument that names no command (or for no command at all), or "".
std::string UnknownCommand(const CLI::App& app, int argc, char** argv) {
  std::string names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + command->get_name();
  }
  const std::string hint = "; the commands are " + names + " (dasr --help describes them, dasr COMMAND --help each)";
  if (argc < 2) return "no command given" + hint;
  const std::string first = argv[1];
  if (first.starts_with("-")) return "";  // --help, --version, or an error CLI11 explains
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (command->get_name() == first) return "";
  }
  return "unknown command '" + first + "'" + hint;
}

}  // namespace

int dasr::Main(int argc, char** argv) {
  CLI::App app{"dasr: Monte Carlo robustness and verification harness for a dual-arm free-floating space robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(dasr::kVersionLine), "Print the version (dasr x.y.z) and exit");

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "Run a campaign (default: the built-in 'default' campaign) into a database");
  AddCampaignRunOptions(run, "campaign file (TOML) or shipped name", "output folder (default: runs/<campaign name>)", &run_args);
  run->add_flag("--fresh", run_args.fresh, "delete an existing database of this folder first");
  run->add_option("--shard", run_args.shard, "run only the trials i, i+n, i+2n, ... (i/n), for array jobs");
  run->add_flag("--dry-run", run_args.dry_run,
                "print the input space (d, each input's block of u and its law) and trial 0's as-applied values; run nothing");
  run->add_flag("--list-parameters", run_args.list_parameters, "the same as dasr params: every parameter a campaign may disperse, and exit");
  RunArgs check_args;
  check_args.campaign = "ci_quick";
  CLI::App* check = app.add_subcommand("check", "Run the shipped CI campaign ci_quick and its [verdict]: exit 0 if proved, 1 if not");
  AddCampaignRunOptions(check, "a campaign with a [verdict] (file or shipped name)",
                        "output folder (default: a new folder under the temporary directory)", &check_args);
  std::string ledger_dir, export_output, replay_output;
  long long replay_trial = -1;
  CLI::App* export_cmd = app.add_subcommand("export", "Write a campaign's trial table as CSV");
  export_cmd->add_option("DIR", ledger_dir, "the campaign's output folder")->required();
  export_cmd->add_option("--output", export_output, "CSV file (default: DIR/trials.csv); - : standard output");
  bool export_wide = false;
  export_cmd->add_flag("--wide", export_wide, "one column per input component, units in the header");
  std::string merge_out;
  std::vector<std::string> merge_shards;
  CLI::App* merge = app.add_subcommand("merge", "Join shards of one campaign (dasr run --shard i/n) into one database");
  merge->add_option("OUT", merge_out, "output folder")->required();
  merge->add_option("SHARD", merge_shards, "shard output folders")->required();
  std::string stats_dir;
  double confidence = 0.9;
  CLI::App* stats = app.add_subcommand("stats", "Pass rates, requirement verdicts, metric statistics and failure drivers");
  stats->add_option("DIR", stats_dir, "the campaign's output folder")->required();
  stats->add_option("--confidence", confidence, "confidence level of every interval")->check(CLI::Range(0.5, 0.9999))->capture_default_str();
  bool stats_json = false, fit_json = false;
  stats->add_flag("--json", stats_json, "print one JSON object");
  std::string report_dir, report_out;
  CLI::App* report = app.add_subcommand("report", "Write a campaign's report: self-contained HTML, Markdown and SVG figures");
  report->add_option("DIR", report_dir, "the campaign's output folder")->required();
  report->add_option("--out", report_out, "report folder (default: DIR/report)");
  report->add_option("--confidence", confidence, "confidence level of every interval")->check(CLI::Range(0.5, 0.9999))->capture_default_str();
  std::string fit_dir;
  CLI::App* fit = app.add_subcommand("fit", "Identify decay rates and fit them against the chosen gains (k_hat = alpha k + beta)");
  fit->add_option("DIR", fit_dir, "the campaign's output folder")->required();
  fit->add_option("--confidence", confidence, "confidence level of the intervals")->check(CLI::Range(0.5, 0.9999))->capture_default_str();
  fit->add_flag("--json", fit_json, "print one JSON object");
  CLI::App* replay = app.add_subcommand("replay", "Rerun one trial bit-for-bit and write its full time series");
  replay->add_option("DIR", ledger_dir, "the campaign's output folder")->required();
  replay->add_option("TRIAL", replay_trial, "trial index")->required();
  replay->add_option("--output", replay_output, "CSV file (default: DIR/replay_trial_<TRIAL>.csv)");
  dasr::FalsifyArgs falsify_args;
  CLI::App* falsify = app.add_subcommand("falsify", "Search a campaign's input space for the input that breaks a requirement");
  falsify->add_option("CAMPAIGN", falsify_args.campaign, "campaign file (TOML) or shipped name")->required();
  falsify->add_option("--requirement", falsify_args.requirement, "the requirement to break, as the campaign writes it "
                                                                  "(default: [falsify] requirement, or the only one)");
  falsify->add_option("--budget", falsify_args.budget, "the most evaluations (default: [falsify] budget, or 1000)")->check(CLI::PositiveNumber);
  falsify->add_option("--method", falsify_args.method, "cmaes (default), de or random")->check(CLI::IsMember({"cmaes", "de", "random"}));
  falsify->add_option("--seed", falsify_args.seed, "the search's seed (default: [falsify] seed, or the campaign's)")->check(CLI::NonNegativeNumber);
  falsify->add_option("--population", falsify_args.population, "evaluations per generation (default: 4 + 3 ln d, at least 8)")
      ->check(CLI::Range(5, 1 << 20));
  falsify->add_option("--sigma-bound", falsify_args.sigma_bound, "k: an unbounded input within k standard deviations (default 3)")
      ->check(CLI::PositiveNumber);
  falsify->add_flag("--no-stop-at-violation", falsify_args.keep_going, "spend the whole budget, past the first violation");
  falsify->add_option("--threads", falsify_args.threads, "worker threads (default: every core)")->check(ThreadsValidator());
  falsify->add_option("--out", falsify_args.out, "output folder (default: runs/<campaign name>-falsify)");
  falsify->add_flag("--fresh", falsify_args.fresh, "delete an existing database of this folder first");
  falsify->add_flag("!--no-report", falsify_args.report, "do not write the report (DIR/report) at the end");
  std::string robot_path, urdf_source, urdf_output;
  CLI::App* robot = app.add_subcommand("robot", "Load and validate a robot file and print its summary (or export it as URDF)");
  robot->add_option("FILE", robot_path, "robot file (TOML, or URDF with its .dasr.toml sidecar); default: the built-in paper robot");
  CLI::App* export_urdf = robot->add_subcommand("export-urdf", "Write a robot as URDF, and its sidecar (NAME.dasr.toml) beside it");
  export_urdf->add_option("FILE", urdf_source, "robot file (TOML or URDF); default: the built-in paper robot");
  export_urdf->add_option("--output", urdf_output, "the URDF file to write (ending in .urdf)")->required();

  std::string scenario_arg, planner_name, plant_model, series_path;
  bool json = false;
  CLI::App* scenario = app.add_subcommand("scenario", "Run one scenario and print its metrics");
  scenario->add_option("SCENARIO", scenario_arg, "scenario file (TOML) or shipped name (S1, S2)")->required();
  scenario->add_flag("--json", json, "print one JSON object");
  scenario->add_option("--planner", planner_name, "override the scenario's planner")
      ->check(CLI::IsMember(dasr::PlannerOptions::Names()));
  scenario->add_option("--plant", plant_model, "override the scenario's plant model (the dynamic one with its [plant] servo keys)")
      ->check(CLI::IsMember({"kinematic", "dynamic"}));
  scenario->add_option("--series", series_path, "also write the time series (one row per control period) as CSV");

  CLI::App* list = app.add_subcommand("list", "List the shipped campaigns, scenarios and robots, and the planners");
  std::string params_scenario = "S1";
  CLI::App* params = app.add_subcommand("params", "Every parameter a campaign may disperse, with its unit and nominal value");
  params->add_option("SCENARIO", params_scenario, "scenario file (TOML) or shipped name")->capture_default_str();

  std::string paper_dir;
  CLI::App* paper = app.add_subcommand("paper", "Run S1 and S2 with both planners; write CSVs, SVG figures and comparison.md");
  paper->add_option("OUTDIR", paper_dir, "output folder (created if missing)")->required();

  if (dasr::cluster::LaunchedByMpi()) mpi = std::make_unique<dasr::cluster::MpiSession>(&argc, &argv);
  if (const std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty()) {
    if (IsRoot()) std::fprintf(stderr, "dasr: error: %s\n", unknown.c_str());
    return kExitInputError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = IsRoot() ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
    return code == 0 ? 0 : kExitInputError;
  }

  try {
    if (run->parsed()) return RunCampaignCommand(run_args);
    if (check->parsed() && check_args.out.empty() && IsRoot()) check_args.out = dasr::NewCheckFolder();
    if (check->parsed()) return RunCampaignCommand(check_args);
    if (falsify->parsed()) return FalsifyCampaign(falsify_args);
    if (!IsRoot()) return 0;  // every other command is one process's work: rank 0 does it
    if (export_cmd->parsed()) return dasr::ExportCommand(ledger_dir, export_output, export_wide);
    if (merge->parsed()) return MergeCommand(merge_out, merge_shards);
    if (report->parsed()) return WriteReport(report_dir, report_out, confidence);
    if (fit->parsed()) {
      return std::printf("%s", (fit_json ? dasr::FitCampaignJson : dasr::FitCampaignText)(fit_dir, confidence).c_str()) < 0;
    }
    if (stats->parsed()) {
      return std::printf("%s", (stats_json ? dasr::CampaignStatsJson : dasr::CampaignStatsText)(stats_dir, confidence).c_str()) < 0;
    }
    if (list->parsed()) return std::printf("%s", dasr::FormatShippedList().c_str()) < 0;
    if (params->parsed()) return std::printf("%s", dasr::FormatParameters(dasr::LoadScenario(params_scenario)).c_str()) < 0;
    if (replay->parsed()) return ReplayCommand(ledger_dir, replay_trial, replay_output);
    if (export_urdf->parsed()) return ExportUrdf(urdf_source, urdf_output);
    if (robot->parsed()) return PrintRobot(robot_path);
    if (scenario->parsed()) return RunOneScenario(scenario_arg, planner_name, plant_model, json, series_path);
    if (paper->parsed()) return WritePaper(paper_dir);
  } catch (const dasr::InputError& e) {
    if (IsRoot()) std::fprintf(stderr, "dasr: error: %s\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dasr: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
