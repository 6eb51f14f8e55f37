// The biofab command: simulates the fusion of bioprinted cell spheroids from a scene file.
// Everything but the terminal check lives in the library (biofab/command.h).
#include "biofab/command.h"

#include <cstdlib>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

int main(int argc, char** argv) {
  // OpenMP threads that spin while they wait for work take the cores of whatever else runs
  // on the machine, and a run of many short parallel loops per step then crawls beside a
  // build (ten times slower with two threads than with one). GNU OpenMP reads its wait
  // policy once, when the program is loaded, so the command asks for the passive policy
  // (unless the user chose one) and starts itself again; if that fails it goes on as it is.
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && setenv("OMP_WAIT_POLICY", "passive", 0) == 0) {
    execv("/proc/self/exe", argv);
  }
  std::vector<std::string> arguments(argv + 1, argv + argc);
  return biofab::biofab_main(arguments, std::cout, std::cerr, isatty(STDERR_FILENO) == 1);
}
