// Version of the devfab library.
#pragma once
#include <string>
namespace devfab {
std::string version();
}  // namespace devfab
