#pragma once

#include <string>
#include <vector>

#include "scenario/run_scenario.h"

namespace dasr {

/// One run of the paper's experiments.
struct PaperRun {
  std::string scenario;  ///< S1 or S2
  std::string planner;   ///< pose_feedback or open_loop
  ScenarioResult result;
  std::vector<double> pulse_starts;  ///< [s], marked on the figures
};

/// What `dasr paper` wrote.
struct PaperReport {
  std::vector<PaperRun> runs;
  std::vector<std::string> files;  ///< every file written, in order
  std::string table_markdown;      ///< the comparison table (also in comparison.md)
};

/// Runs S1 and S2 with the pose-feedback and the comparison (open_loop) planner and writes to
/// `outdir` (created if missing): one CSV time series per run, SVG figures mirroring the paper's
/// Figures 3-8 (gnuplot), and comparison.md setting the paper's numbers beside ours.
/// Throws InputError if `outdir` cannot be written, std::runtime_error if gnuplot fails.
PaperReport WritePaperReport(const std::string& outdir);

/// The first time after which the end-effector errors stay below `fraction` of their maxima
/// (position and attitude both), or a negative value if they never settle.
double SettlingTime(const std::vector<SeriesRow>& series, double fraction);

}  // namespace dasr
