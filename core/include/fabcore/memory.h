// What a machine can give a process, so that the readers and the commands refuse, before
// they allocate, what would not fit, and say how much they expect to need.
#pragma once

#include <cstdint>
#include <string>

namespace fabcore {

// The memory the system could give this process now: MemAvailable of /proc/meminfo (Linux),
// else the physical pages free; 0 when neither is known. FAB_MEMORY_LIMIT (bytes, with an
// optional K, M or G suffix) replaces it: lower, for a job that must stay within a share of
// a machine; higher, to run what the estimates refuse (with swap, or when they are too
// cautious for an input).
std::uint64_t available_memory_bytes();

// "820 MiB", "1.5 GiB": a byte count for people.
std::string memory_text(double bytes);

// Throws InputError "<what> needs about <needed>, more than the <available> this machine has
// free; <advice>" when `needed` bytes exceed the available memory (never when it is unknown).
void require_memory(double needed, const std::string& what, const std::string& advice);

}  // namespace fabcore
