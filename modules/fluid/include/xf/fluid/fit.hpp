#pragma once
// Sizing of the fluid working sets, shared by the SPH core and the fluid systems.
#include <cstddef>

namespace xf::fluid {

// Sizes v to n, growing the capacity to n plus 1/16 instead of doubling: a working set follows the
// largest input it has seen (these sets are most of the fluid's memory per particle).
template <class Vector>
void fit(Vector& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.resize(n);
}

}  // namespace xf::fluid
