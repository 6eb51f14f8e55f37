// Mathematical constants of the toolkit, defined once (C++17 has no std::numbers).
#pragma once

namespace fabcore {

inline constexpr double pi = 3.14159265358979323846;

}  // namespace fabcore
