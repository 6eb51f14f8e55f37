#include "devfab/version.h"
namespace devfab {
std::string version() { return "0.1.0"; }
}  // namespace devfab
