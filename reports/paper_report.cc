#include "reports/paper_report.h"

#include <filesystem>
#include <fmt/format.h>

#include "common/input_error.h"
#include "reports/gnuplot.h"
#include "scenario/series_csv.h"
#include "scenario/scenario_file.h"

namespace dasr {
namespace {

// Columns of WriteSeriesCsv, 1-based as gnuplot counts them.
enum Column {
  kT = 1, kEeX, kEeY, kEeZ, kEeNorm, kEeRx, kEeRy, kEeRz, kEeAngle,
  kVx, kVy, kVz, kWx, kWy, kWz, kBaseX, kBaseY, kBaseZ, kBaseNorm, kBaseRx, kBaseRy, kBaseRz, kBaseAngle,
};

const PaperRun& Find(const std::vector<PaperRun>& runs, const std::string& scenario, const std::string& planner) {
  for (const PaperRun& r : runs) {
    if (r.scenario == scenario && r.planner == planner) return r;
  }
  throw std::logic_error("no run " + scenario + "/" + planner);
}

std::string CsvName(const PaperRun& r) { return r.scenario + "_" + r.planner + ".csv"; }

// A panel of one run: the columns listed (each scaled), labelled, with the singular interval shaded.
std::string Panel(const std::string& dir, const PaperRun& run, const std::string& title, const std::string& ylabel,
                  const std::vector<std::pair<int, std::string>>& columns, double scale, bool log_y = false) {
  std::string s = fmt::format("set title {}\nset ylabel {}\n", GnuplotQuote(title), GnuplotQuote(ylabel));
  s += "unset object 1\nunset arrow\n";
  for (double t : run.pulse_starts) {
    s += fmt::format("set arrow from {},graph 0 to {},graph 1 nohead dashtype 2 lc rgb '#888888'\n", t, t);
  }
  if (run.result.metrics.singular_interval_s) {
    s += fmt::format("set object 1 rect from {},graph 0 to {},graph 1 fc rgb '#e8e8e8' fs solid noborder behind\n",
                     run.result.metrics.singular_interval_s->first, run.result.metrics.singular_interval_s->second);
  }
  s += log_y ? "set logscale y\nset format y '10^{%L}'\n" : "unset logscale y\nset format y '%g'\n";
  const std::string file = GnuplotQuote((std::filesystem::path(dir) / CsvName(run)).string());
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#000000"};
  s += "plot ";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    s += fmt::format("{}{} every 10 using 1:(${}*{}) with lines lw 1.5 lc rgb '{}' title {}", i ? ", " : "", file,
                     columns[i].first, scale, colours[i % 4], GnuplotQuote(columns[i].second));
  }
  return s + "\n";
}

std::string Figure(const std::string& svg, int panels) {
  return fmt::format(
      "set terminal svg size 900,{} dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
      "set output {}\nset datafile separator ','\nset key inside right top opaque box\nset grid\n"
      "set lmargin 12\nset rmargin 4\n"
      "set xlabel 't [s]'\nset multiplot layout {},1\n",
      330 * panels, GnuplotQuote(svg), panels);
}

std::string Sci(double x) { return fmt::format("{:.3e}", x); }

}  // namespace

double SettlingTime(const std::vector<SeriesRow>& series, double fraction) {
  double max_p = 0.0, max_a = 0.0;
  for (const SeriesRow& r : series) {
    max_p = std::max(max_p, r.ee_position_error.norm());
    max_a = std::max(max_a, r.ee_rotation_error_deg.norm());
  }
  for (std::size_t i = series.size(); i-- > 0;) {
    if (series[i].ee_position_error.norm() > fraction * max_p || series[i].ee_rotation_error_deg.norm() > fraction * max_a) {
      return i + 1 < series.size() ? series[i + 1].t : -1.0;
    }
  }
  return series.empty() ? -1.0 : series.front().t;
}

namespace {

using Columns = std::vector<std::pair<int, std::string>>;

// One panel of a figure: a run's columns, scaled, titled.
struct PanelSpec {
  const PaperRun* run;
  std::string title, ylabel;
  Columns columns;
  double scale;
  bool log_y = false;
};

// One figure: its file name and its panels, top to bottom.
struct FigureSpec {
  std::string file;
  std::vector<PanelSpec> panels;
};

// OUT as an absolute path (so that gnuplot cannot read an output name as "|command"), created if
// missing; throws InputError if it cannot be.
std::string MakeOutputFolder(const std::string& outdir_as_given) {
  const std::string outdir = std::filesystem::absolute(outdir_as_given).string();
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw InputError(outdir + ": cannot create directory (" + ec.message() + ")");
  return outdir;
}

// Runs S1 and S2 with each planner, recording the series, and writes each run's CSV into `outdir`.
void RunExperiments(const std::string& outdir, PaperReport* report) {
  for (const char* scenario_name : {"S1", "S2"}) {
    for (const char* planner : {"pose_feedback", "open_loop"}) {
      Scenario scenario = LoadScenario(scenario_name);
      scenario.planner = PlannerOptions::ForName(planner, scenario.planner);
      RunOptions options;
      options.record_series = true;
      PaperRun run{scenario_name, planner, RunScenario(scenario, options), {}};
      for (const Disturbance& d : scenario.plant.disturbances) run.pulse_starts.push_back(d.start);
      const std::string csv = (std::filesystem::path(outdir) / CsvName(run)).string();
      WriteSeriesCsv(csv, run.result.series);
      report->files.push_back(csv);
      report->runs.push_back(std::move(run));
    }
  }
}

// The figures mirroring the paper's Figures 3-8, and the S2 end-effector errors, from `runs`.
std::vector<FigureSpec> PaperFigures(const std::vector<PaperRun>& runs) {
  const PaperRun& s1 = Find(runs, "S1", "pose_feedback");
  const PaperRun& s1x = Find(runs, "S1", "open_loop");
  const PaperRun& s2 = Find(runs, "S2", "pose_feedback");
  const PaperRun& s2x = Find(runs, "S2", "open_loop");
  const std::string pf = "pose feedback", ol = "open loop (stand-in for Xu et al.)";
  const Columns ee_p = {{kEeX, "e_x"}, {kEeY, "e_y"}, {kEeZ, "e_z"}, {kEeNorm, "|e_{p}|"}};
  const Columns ee_r = {{kEeRx, "r_x"}, {kEeRy, "r_y"}, {kEeRz, "r_z"}, {kEeAngle, "angle"}};
  const Columns v = {{kVx, "v_x"}, {kVy, "v_y"}, {kVz, "v_z"}};
  const Columns w = {{kWx, "w_x"}, {kWy, "w_y"}, {kWz, "w_z"}};
  const Columns b_p = {{kBaseX, "e_x"}, {kBaseY, "e_y"}, {kBaseZ, "e_z"}, {kBaseNorm, "|e_{p}|"}};
  const Columns b_r = {{kBaseRx, "r_x"}, {kBaseRy, "r_y"}, {kBaseRz, "r_z"}, {kBaseAngle, "angle"}};
  const std::string note = " (grey: σ_{min}(J_{m}) < ξ)";
  constexpr double kDeg = 57.29577951308232;
  return {
      {"fig3_S1_end_effector_position_error.svg",
       {{&s1, "Fig. 3 - S1 end-effector position error, " + pf + note, "error [mm]", ee_p, 1e3},
        {&s1x, "S1 end-effector position error, " + ol, "error [mm]", ee_p, 1e3}}},
      {"fig3b_S1_end_effector_error_log.svg",
       {{&s1, "S1 |e_{p}|, log scale: exponential decay after the crossing", "|e_{p}| [m]", {{kEeNorm, pf}}, 1.0, true},
        {&s1x, "S1 |e_{p}|, log scale", "|e_{p}| [m]", {{kEeNorm, ol}}, 1.0, true}}},
      {"fig4_S1_end_effector_attitude_error.svg",
       {{&s1, "Fig. 4 - S1 end-effector attitude error (rotation vector), " + pf, "error [deg]", ee_r, 1.0},
        {&s1x, "S1 end-effector attitude error, " + ol, "error [deg]", ee_r, 1.0}}},
      {"fig5_S1_base_velocity.svg",
       {{&s1, "Fig. 5 - S1 base linear velocity, " + pf, "v_{0} [mm/s]", v, 1e3},
        {&s1, "S1 base angular velocity, " + pf, "ω_{0} [deg/s]", w, kDeg}}},
      {"fig6_S2_base_velocity.svg",
       {{&s2, "Fig. 6 - S2 disturbed base linear velocity (dashed: the pulse), " + pf, "v_{0} [mm/s]", v, 1e3},
        {&s2, "S2 disturbed base angular velocity, " + pf, "ω_{0} [deg/s]", w, kDeg}}},
      {"fig7_S2_base_position_error.svg",
       {{&s2, "Fig. 7 - S2 base position error, " + pf, "error [mm]", b_p, 1e3},
        {&s2x, "S2 base position error, " + ol, "error [mm]", b_p, 1e3}}},
      {"fig8_S2_base_attitude_error.svg",
       {{&s2, "Fig. 8 - S2 base attitude error, " + pf, "error [deg]", b_r, 1.0},
        {&s2x, "S2 base attitude error, " + ol, "error [deg]", b_r, 1.0}}},
      {"figS2_end_effector_errors.svg",
       {{&s2, "S2 end-effector position error, " + pf, "error [mm]", ee_p, 1e3},
        {&s2, "S2 end-effector attitude error, " + pf, "error [deg]", ee_r, 1.0}}},
  };
}

// Draws `figures` into `outdir` with one gnuplot run, listing each SVG in report->files; throws
// std::runtime_error if gnuplot fails.
void DrawPaperFigures(const std::string& outdir, const std::vector<FigureSpec>& figures, PaperReport* report) {
  std::string script;
  for (const FigureSpec& f : figures) {
    const std::string path = (std::filesystem::path(outdir) / f.file).string();
    report->files.push_back(path);
    script += Figure(path, static_cast<int>(f.panels.size()));
    for (const PanelSpec& p : f.panels) script += Panel(outdir, *p.run, p.title, p.ylabel, p.columns, p.scale, p.log_y);
    script += "unset multiplot\n";
  }
  RunGnuplot(script);
}

// The Markdown table setting the paper's numbers beside ours.
std::string ComparisonTable(const std::vector<PaperRun>& runs) {
  const PaperRun& s1 = Find(runs, "S1", "pose_feedback");
  auto interval = [](const ScenarioMetrics& m) {
    return m.singular_interval_s ? fmt::format("{:.3f}-{:.3f} s", m.singular_interval_s->first, m.singular_interval_s->second)
                                 : std::string("none");
  };
  const ScenarioMetrics& a = s1.result.metrics;
  const ScenarioMetrics& b = Find(runs, "S1", "open_loop").result.metrics;
  const ScenarioMetrics& c = Find(runs, "S2", "pose_feedback").result.metrics;
  const ScenarioMetrics& d = Find(runs, "S2", "open_loop").result.metrics;
  const double settle = SettlingTime(s1.result.series, 0.01);
  std::string t = "| experiment | quantity | paper | dasr |\n|---|---|---|---|\n";
  t += fmt::format("| S1, pose feedback | max end-effector position error | 4.521e-4 m | {} m |\n", Sci(a.max_position_error_m));
  t += fmt::format("| S1, pose feedback | max end-effector attitude error | 1.39 deg | {:.4f} deg |\n", a.max_attitude_error_deg);
  t += fmt::format("| S1, pose feedback | errors converged by (below 1% of their maxima for good) | 12.65 s | {:.2f} s |\n", settle);
  t += fmt::format("| S1, pose feedback | final errors | ~0 | {} m, {} deg |\n", Sci(a.final_position_error_m), Sci(a.final_attitude_error_deg));
  t += fmt::format("| S1 | singular interval (sigma_min(J_m) < xi) | 2.95-8.12 s | {} |\n", interval(a));
  t += fmt::format("| S1, comparison (Xu) | max end-effector position error | 3.501e-3 m | {} m |\n", Sci(b.max_position_error_m));
  t += fmt::format("| S1, comparison (Xu) | max end-effector attitude error | 1.86 deg | {:.4f} deg |\n", b.max_attitude_error_deg);
  t += fmt::format("| S1, comparison (Xu) | final errors | error stays | {} m, {:.4f} deg |\n", Sci(b.final_position_error_m), b.final_attitude_error_deg);
  t += fmt::format("| S2, pose feedback | max end-effector position error | 1.9e-3 m | {} m |\n", Sci(c.max_position_error_m));
  t += fmt::format("| S2, pose feedback | max end-effector attitude error | 0.113 deg | {:.4f} deg |\n", c.max_attitude_error_deg);
  t += fmt::format("| S2, pose feedback | max base position / attitude error | - | {} m, {:.4f} deg |\n", Sci(c.max_base_position_error_m), c.max_base_attitude_error_deg);
  t += fmt::format("| S2, pose feedback | base held within 1 mm / 0.1 deg after the pulse | errors converge | {:.2f} s, ended by {} |\n", c.base_hold_s, c.base_hold_end);
  t += fmt::format("| S2, comparison (Xu) | max end-effector position error | 4e-3 m | {} m |\n", Sci(d.max_position_error_m));
  t += fmt::format("| S2, comparison (Xu) | max end-effector attitude error | 0.126 deg | {:.4f} deg |\n", d.max_attitude_error_deg);
  t += fmt::format("| S2, comparison (Xu) | final errors | error stays | {} m, {:.4f} deg |\n", Sci(d.final_position_error_m), d.final_attitude_error_deg);
  return t;
}

// comparison.md: what was run, the table, why the numbers differ, links to the SVGs among `files`.
std::string ComparisonMarkdown(const std::string& table, const std::vector<std::string>& files) {
  std::string md = "# dasr paper: the paper's experiments beside ours\n\n";
  md += "Generated by `dasr paper`. S1 and S2 are the reference scenarios of ../shared/REFERENCE.md, run with the\n"
        "pose-feedback planner (eqs. 19-29 with ERRATA E1-E5) and the comparison planner `open_loop`\n"
        "(k_e = k_0 = 0, the stand-in for Xu et al., ERRATA P3). Time series: the CSV files beside this one.\n\n";
  md += table;
  md += "\nThe numbers cannot match the paper's exactly: the paper does not give its joint axes (G1), its Euler\n"
        "convention (G2), the numeric desired path of its Figure 2 (G3), its gains, threshold, damping and control\n"
        "period (G4), or the size, direction and duration of its disturbance and how the planner knew P and L (G5);\n"
        "REFERENCE.md fixes each of these, so our path, and with it when and how deeply the wrist becomes singular,\n"
        "differ from the paper's. What must and does carry over is the shape: with pose feedback the error\n"
        "accumulated in the singular region decays exponentially once the arm leaves it, while the comparison\n"
        "planner keeps it. In S2 the linear impulse makes the system's centre of mass drift for good (ERRATA P1):\n"
        "the balance arm holds the base only until it runs out of workspace (its J_Tw^b becomes singular), after\n"
        "which the base and end-effector errors grow again; the paper's 'errors converge' holds only before that.\n"
        "Once the balance arm has folded (theta3b near -pi) its damped inverse chatters at the control rate\n"
        "(Figure 6 after about 12 s): ERRATA P2's caveat that the proved decay holds only outside singular regions.\n\n";
  md += "Figures: ";
  for (const std::string& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    if (f.size() > 4 && f.substr(f.size() - 4) == ".svg") md += "[" + name + "](" + name + ") ";
  }
  return md + "\n";
}

}  // namespace

PaperReport WritePaperReport(const std::string& outdir_as_given) {
  const std::string outdir = MakeOutputFolder(outdir_as_given);
  PaperReport report;
  RunExperiments(outdir, &report);
  DrawPaperFigures(outdir, PaperFigures(report.runs), &report);
  report.table_markdown = ComparisonTable(report.runs);
  const std::string md_path = (std::filesystem::path(outdir) / "comparison.md").string();
  WriteFileAtomically(md_path, ComparisonMarkdown(report.table_markdown, report.files));
  report.files.push_back(md_path);
  return report;
}

}  // namespace dasr
