// The biofab command: simulates the fusion of bioprinted cell spheroids from a scene file.
// Everything but the terminal check lives in the library (biofab/command.h).
#include "biofab/command.h"

#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

int main(int argc, char** argv) {
  std::vector<std::string> arguments(argv + 1, argv + argc);
  return biofab::biofab_main(arguments, std::cout, std::cerr, isatty(STDERR_FILENO) == 1);
}
