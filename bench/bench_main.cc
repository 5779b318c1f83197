// dasr_bench's main: Google Benchmark's BENCHMARK_MAIN, with the display reporter (the one
// --benchmark_format picks) wrapped so that it also keeps each benchmark's time, and after the runs
// the ratio of dasr's S1 loop (scenario_bench.cc) to the MuJoCo anchor (mujoco_anchor_bench.cc):
//   dasr/MuJoCo per control step (CPU time): far 5.2 us / 26.1 us = 0.20 (5.0x faster); singular ...
// and of the kinematic plant's S1 step to the dynamic plant's (both scenario_bench.cc).
// Only pairs whose two benchmarks both ran are printed (--benchmark_filter). With repetitions the
// median aggregate is used, else the mean of the runs. The times are CPU time (the "CPU" column):
// these benchmarks are single-threaded, so on a quiet machine it equals the real time, and on a
// shared one it leaves out the time the process waited for a core, which swings the real time by 2x
// when other builds run. The line goes to standard output under the console format, and to
// standard error under json or csv, so that their output stays parseable.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace {

// Each benchmark's CPU time per iteration [s]: its median aggregate if one was reported, else the
// mean over its runs. Errored runs are left out.
class TimeCollector {
 public:
  void Add(const benchmark::BenchmarkReporter::Run& run) {
    if (run.error_occurred) return;
    Entry& e = entries_[run.run_name.function_name];
    const double seconds = run.GetAdjustedCPUTime() / Multiplier(run.time_unit);
    if (run.run_type == benchmark::BenchmarkReporter::Run::RT_Aggregate) {
      if (run.aggregate_name == "median") {
        e.median_s = seconds;
        e.has_median = true;
      }
    } else {
      e.sum_s += seconds;
      ++e.runs;
    }
  }

  // False if the benchmark did not run (or only errored).
  bool Get(const std::string& name, double* seconds) const {
    const auto it = entries_.find(name);
    if (it == entries_.end()) return false;
    if (it->second.has_median) *seconds = it->second.median_s;
    else if (it->second.runs > 0) *seconds = it->second.sum_s / it->second.runs;
    else return false;
    return true;
  }

 private:
  static double Multiplier(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond: return 1e9;
      case benchmark::kMicrosecond: return 1e6;
      case benchmark::kMillisecond: return 1e3;
      case benchmark::kSecond: return 1.0;
    }
    return 1.0;
  }
  struct Entry {
    double median_s = 0.0, sum_s = 0.0;
    bool has_median = false;
    int runs = 0;
  };
  std::map<std::string, Entry> entries_;
};

// Forwards everything to the display reporter and keeps the times.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  CollectingReporter(benchmark::BenchmarkReporter* display, TimeCollector* times) : display_(display), times_(times) {}
  bool ReportContext(const Context& context) override { return display_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    display_->ReportRuns(runs);
    for (const Run& run : runs) times_->Add(run);
  }
  void Finalize() override { display_->Finalize(); }

 private:
  benchmark::BenchmarkReporter* display_;
  TimeCollector* times_;
};

struct Pair {
  const char* label;
  const char* dasr;
  const char* mujoco;
  double unit;  // seconds per printed unit
  const char* unit_name;
};

// "dasr/MuJoCo per control step (CPU time): far 5.2 us / 26.1 us = 0.20 (5.0x faster); singular ...", one line
// per group with at least one pair that ran; empty if none did.
std::string RatioLines(const TimeCollector& times) {
  struct Group {
    const char* title;
    std::vector<Pair> pairs;
  };
  const std::vector<Group> groups = {
      {"dasr/MuJoCo per control step (CPU time)",
       {{"far", "BM_S1ControlStepFarFromSingular", "BM_MujocoPlannerLoopStep", 1e-6, "us"},
        {"singular", "BM_S1ControlStepInSingularRegion", "BM_MujocoPlannerLoopStep", 1e-6, "us"}}},
      {"dasr/MuJoCo whole 20-s S1 run at 1 kHz (CPU time)",
       {{"", "BM_S1WholeRun", "BM_MujocoPlannerLoopWholeRun", 1e-3, "ms"}}},
      {"kinematic/dynamic plant per control step (CPU time)",
       {{"far", "BM_S1ControlStepFarFromSingular", "BM_S1DynamicControlStepFarFromSingular", 1e-6, "us"},
        {"singular", "BM_S1ControlStepInSingularRegion", "BM_S1DynamicControlStepInSingularRegion", 1e-6, "us"},
        {"whole run", "BM_S1WholeRun", "BM_S1DynamicWholeRun", 1e-3, "ms"}}},
  };
  std::string out;
  for (const Group& group : groups) {
    std::string line;
    for (const Pair& pair : group.pairs) {
      double dasr_s = 0.0, mujoco_s = 0.0;
      if (!times.Get(pair.dasr, &dasr_s) || !times.Get(pair.mujoco, &mujoco_s) || mujoco_s <= 0.0 || dasr_s <= 0.0)
        continue;
      const double ratio = dasr_s / mujoco_s;
      char buffer[200];
      std::snprintf(buffer, sizeof(buffer), "%s%s%.3g %s / %.3g %s = %.2f (%.1fx %s)", line.empty() ? "" : "; ",
                    *pair.label ? (std::string(pair.label) + " ").c_str() : "", dasr_s / pair.unit, pair.unit_name,
                    mujoco_s / pair.unit, pair.unit_name, ratio, ratio <= 1.0 ? 1.0 / ratio : ratio,
                    ratio <= 1.0 ? "faster" : "slower");
      line += buffer;
    }
    if (!line.empty()) out += std::string(group.title) + ": " + line + "\n";
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::BenchmarkReporter* display = benchmark::CreateDefaultDisplayReporter();  // owned by the library
  TimeCollector times;
  CollectingReporter reporter(display, &times);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const std::string ratios = RatioLines(times);
  if (!ratios.empty()) {
    const bool console = dynamic_cast<benchmark::ConsoleReporter*>(display) != nullptr;
    (console ? display->GetOutputStream() : display->GetErrorStream()) << ratios << std::flush;
  }
  benchmark::Shutdown();
  return 0;
}
