// Available memory and the refusal of what would not fit (memory.h).
#include "fabcore/memory.h"

#include "fabcore/error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fabcore {

namespace {

// MemAvailable in bytes, 0 when /proc/meminfo does not say.
std::uint64_t meminfo_available() {
  std::ifstream file("/proc/meminfo");
  std::string key;
  std::uint64_t kilobytes = 0;
  std::string unit;
  while (file >> key >> kilobytes >> unit) {
    if (key == "MemAvailable:") return kilobytes * 1024u;
  }
  return 0;
}

// FAB_MEMORY_LIMIT in bytes (0 when unset or unreadable).
std::uint64_t configured_limit() {
  const char* text = std::getenv("FAB_MEMORY_LIMIT");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (!(value > 0.0) || !std::isfinite(value)) return 0;
  double scale = 1.0;
  if (*end == 'K' || *end == 'k') scale = 1024.0;
  if (*end == 'M' || *end == 'm') scale = 1024.0 * 1024.0;
  if (*end == 'G' || *end == 'g') scale = 1024.0 * 1024.0 * 1024.0;
  return static_cast<std::uint64_t>(value * scale);
}

}  // namespace

std::uint64_t available_memory_bytes() {
  if (const std::uint64_t limit = configured_limit(); limit > 0) return limit;
  std::uint64_t available = meminfo_available();
  if (available == 0) {
    const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) available = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  }
  return available;
}

std::string memory_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 5) {
    bytes /= 1024.0;
    ++unit;
  }
  char text[64];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : (bytes < 10.0 ? "%.1f %s" : "%.0f %s"), bytes, units[unit]);
  return text;
}

void require_memory(double needed, const std::string& what, const std::string& advice) {
  const std::uint64_t available = available_memory_bytes();
  if (available == 0 || !(needed > static_cast<double>(available))) return;
  throw InputError(what + " needs about " + memory_text(needed) + ", more than the " +
                   memory_text(static_cast<double>(available)) + " this machine has free; " + advice);
}

}  // namespace fabcore
