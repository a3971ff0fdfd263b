#pragma once
// Wetness: what running drops leave on the skin, per vertex of the face (0 dry … 1 soaked). On the
// Face entity; the surface constraint adds to it where attached drops pass and dries it
// exponentially; the renderer reads `value` (one entry per mesh vertex) for darker, glossier skin.
#include <cstdint>
#include <tuple>
#include <vector>

namespace xf {

struct Wetness {
  // Drying takes a value below this to exactly 0 (dry): a film a millionth of soaked is invisible,
  // and a vertex left to dry for the better part of an hour would otherwise spend minutes in
  // subnormal floats (slow arithmetic on many CPUs) on its way to 0.
  static constexpr float dry_below = 1.0e-6f;
  std::vector<float> value;   // per vertex of the Face's mesh, 0..1
  float drying_time = 30.0f;  // s, e-folding time of evaporation (a thin film on warm skin: tens of s)
  float deposit = 0.02f;      // wetness a sliding particle adds per tick to the corners of its triangle
};

constexpr auto xf_fields(const Wetness*) {
  return std::tuple{&Wetness::value, &Wetness::drying_time, &Wetness::deposit};
}

}  // namespace xf
