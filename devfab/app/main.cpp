// The devfab command: ruling patches of a triangle mesh (thesis 3.2 and 4.2). Everything
// lives in the library (devfab/command.h).
#include "devfab/command.h"

#include <malloc.h>

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  // Every evaluation of the layout factorises a new morph, whose factor (126 MB on an
  // 80 000-face torus) is larger than glibc's largest dynamic mmap threshold (32 MB): each
  // one was mapped afresh and zeroed page by page through the kernel. Served from the heap
  // and kept there when freed, the next factor reuses the same pages (`devfab run` on that
  // torus at emax 0.02: 28.1 s to 23.0 s, peak memory 0.46 to 0.50 GB, the same result).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  return devfab::devfab_main(arguments, std::cout, std::cerr);
}
