#pragma once
// Sizing of the fluid working sets, shared by the SPH core and the fluid systems.
#include <cstddef>

namespace xf::fluid {

// Sizes v to n. When n does not fit, the capacity grows to n plus 1/16 instead of doubling (what
// std::vector's own growth does), so a working set follows the largest input it has seen, not up
// to twice it: these sets are most of the fluid's memory per particle (S2 counts them), and they
// stop growing once the faces are full.
template <class Vector>
void fit(Vector& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.resize(n);
}

}  // namespace xf::fluid
