// Version of the biofab library.
#pragma once
#include <string>
namespace biofab {
std::string version();
}  // namespace biofab
