#pragma once
// Hermite smoothstep, as GLSL defines it: 0 below e0, 1 above e1, 3t² − 2t³ between. The one copy
// every module uses (the shaders use GLSL's own).
#include <algorithm>

namespace xf {

constexpr float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace xf
