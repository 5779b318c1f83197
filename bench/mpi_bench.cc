// The MPI path against threads in one process: trials per second of `mpirun -n 2 dasr run` with
// one thread per rank against `dasr run --threads 2` (and 1), on 48 S1 trials (about 120 ms each)
// and on 10,000 trials of 0.6 ms where the bookkeeping shows. Each iteration runs the real program;
// the time is the run's own ("N this run, T s"), without mpirun's start-up.
// Run: build/release/dasr_bench --benchmark_filter=Mpi --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

namespace {

struct Workload {
  const char* file;
  std::int64_t trials;
};
const Workload kWorkloads[] = {{"/bench/data/mpi_S1.toml", 48}, {"/bench/data/bookkeeping_10000.toml", 10000}};

// Runs the command; the "(N this run, T s)" seconds it prints, or -1.
double RunSeconds(const std::string& command) {
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string out;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
  if (pclose(pipe) != 0) return -1;
  std::smatch m;
  return std::regex_search(out, m, std::regex("this run, ([0-9.]+) s\\)")) ? std::stod(m[1].str()) : -1;
}

// range(0): MPI ranks (0: no mpirun); range(1): threads per rank; range(2): workload.
void BM_MpiCampaign(benchmark::State& bench) {
  const int ranks = static_cast<int>(bench.range(0)), threads = static_cast<int>(bench.range(1));
  const Workload& w = kWorkloads[bench.range(2)];
  const std::string out = (std::filesystem::temp_directory_path() / "dasr_mpi_bench").string();
  const std::string launcher = ranks > 0 ? "mpirun --allow-run-as-root --oversubscribe -n " + std::to_string(ranks) + " " : "";
  const std::string command = launcher + DASR_BINARY + " run " + DASR_SOURCE_DIR + w.file + " --threads " +
                              std::to_string(threads) + " --fresh --no-report --out " + out;
  for (auto _ : bench) {
    const double seconds = RunSeconds(command);
    if (seconds <= 0) {
      bench.SkipWithError(("failed: " + command).c_str());
      break;
    }
    bench.SetIterationTime(seconds);
  }
  bench.SetItemsProcessed(bench.iterations() * w.trials);
  bench.SetLabel(std::string(ranks > 0 ? std::to_string(ranks) + " ranks" : "1 process") + " x " + std::to_string(threads) +
                 (threads == 1 ? " thread" : " threads") + (bench.range(2) == 0 ? ", S1 trials" : ", 0.6-ms trials"));
  std::filesystem::remove_all(out);
}
BENCHMARK(BM_MpiCampaign)
    ->Args({0, 2, 0})
    ->Args({2, 1, 0})
    ->Args({0, 1, 0})
    ->Args({0, 2, 1})
    ->Args({2, 1, 1})
    ->UseManualTime()
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
