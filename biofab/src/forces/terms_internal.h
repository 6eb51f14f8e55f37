// What a caller asks of a conservative force term, named at the call site instead of bare
// booleans: whether it sums its energy, and whether the solid's plastic strain flows.
#pragma once

namespace biofab::detail {

enum class Energy { Skip, Sum };
// Plastic flow after the stresses (thesis algorithm 2), or the plastic strain held.
enum class Plasticity { Hold, Flow };

}  // namespace biofab::detail
