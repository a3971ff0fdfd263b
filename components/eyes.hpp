#pragma once
// Eyes: the autonomic state of a character's eyes, on the Face entity. The eyes system moves it
// with emotion and crying; the renderer reads it (pupil size, bloodshot sclera, brimming tear film).
#include <tuple>

namespace xf {

struct Eyes {
  float pupil_dilation = 0.35f;  // 0 constricted (2 mm pupil) .. 1 dilated (7.6 mm); 0.35 calm indoors
  float redness = 0.0f;          // 0 white sclera .. 1 bloodshot, builds while crying, fades over minutes
  float tear_film = 0.0f;        // 0 resting film .. 1 brimming; stays glistening a while after crying
};

constexpr auto xf_fields(const Eyes*) { return std::tuple{&Eyes::pupil_dilation, &Eyes::redness, &Eyes::tear_film}; }

}  // namespace xf
