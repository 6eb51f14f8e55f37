#include "biofab/version.h"
namespace biofab {
std::string version() { return "0.1.0"; }
}  // namespace biofab
