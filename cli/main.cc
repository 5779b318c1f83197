// The dasr program: the command line of cli/main.h with the shipped planners only.
#include "cli/main.h"

int main(int argc, char** argv) { return dasr::Main(argc, argv); }
