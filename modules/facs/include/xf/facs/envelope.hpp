#pragma once
// Onset → apex → offset envelopes, evaluated analytically from elapsed time.
//
// When an AU's target rises, the intensity eases up over the AU's onset duration (onset), holds
// at the target (apex) for as long as the target stays, and when the target falls it eases down
// over the offset duration (offset). A target that changes mid-segment starts a new segment from
// the value the curve had at that moment, so the curve is continuous. Because the value is a
// function of (segment start, duration, now) and never of the tick length, the curve sampled at
// ticks of 1/30, 1/60 or 1/120 s is the same curve (up to float rounding of the segment times).
#include <cstdint>

#include <components/au_pose.hpp>

namespace xf::facs {

// Smoothstep 3u^2 - 2u^3: zero velocity at both ends, like a muscle accelerating out of rest and
// settling into the apex (FACS onsets and offsets are smooth, not linear ramps).
float ease(float u);

// The envelope value of a channel at world time t_ns.
float evaluate(const AuChannel& c, std::int64_t t_ns);

// Sets a new target at time t_ns (a no-op when the target is unchanged): the segment restarts
// from the current value, with the onset duration when rising and the offset duration when falling.
void retarget(AuChannel& c, float target, std::int64_t t_ns, float onset_s, float offset_s);

// An autonomic blink (AU45) as a pulse: closing, a short closed phase, reopening. Returns the lid
// closure 0..1 at `since_start_s` seconds after the blink began (0 outside the blink).
struct BlinkShape {
  float close_s = 0.10f;  // VanderWerf et al. 2003: the lid closes in ~0.1 s
  float hold_s = 0.03f;
  float open_s = 0.17f;  // and reopens more slowly, ~0.15-0.2 s
  [[nodiscard]] float total_s() const { return close_s + hold_s + open_s; }
};
float blink_value(const BlinkShape& shape, double since_start_s);

}  // namespace xf::facs
