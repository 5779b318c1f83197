// my_dasr: dasr's whole command line (run, report, fit, falsify, mpirun, ...) with the planner
// "resolved_rate" registered beside the shipped ones.
#include <dasr/cli/main.h>
#include <dasr/planner/controller.h>

#include "resolved_rate.h"

int main(int argc, char** argv) {
  dasr::RegisterPlanner("resolved_rate", custom::ResolvedRateDefinition());
  return dasr::Main(argc, argv);
}
