#pragma once

namespace dasr {

/// The whole dasr command line (run, check, falsify, replay, report, fit, stats, scenario, robot,
/// params, list, export, merge, paper; under mpirun too) as a library call, so that a program that
/// registers its own planners (planner/controller.h: RegisterPlanner) is a complete dasr:
///
///   int main(int argc, char** argv) {
///     dasr::RegisterPlanner("mine", definition);
///     return dasr::Main(argc, argv);
///   }
///
/// Returns the exit code: 0 success, 1 a failed verdict or run, 2 an input error (the message,
/// naming the file, key and value, goes to standard error).
int Main(int argc, char** argv);

}  // namespace dasr
