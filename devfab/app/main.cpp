// The devfab command: ruling patches of a triangle mesh (thesis 3.2 and 4.2). Everything
// lives in the library (devfab/command.h).
#include "devfab/command.h"

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  return devfab::devfab_main(arguments, std::cout, std::cerr);
}
