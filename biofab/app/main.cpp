// The biofab command.
#include "biofab/version.h"
#include <cstdio>
int main() {
  std::printf("biofab %s\n", biofab::version().c_str());
  return 0;
}
