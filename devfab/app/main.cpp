// The devfab command.
#include "devfab/version.h"
#include <cstdio>
int main() {
  std::printf("devfab %s\n", devfab::version().c_str());
  return 0;
}
