#include "xf/facs/envelope.hpp"

#include <algorithm>
#include <cmath>

namespace xf::facs {

float ease(float u) {
  const float x = std::clamp(u, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

float evaluate(const AuChannel& c, std::int64_t t_ns) {
  if (!(c.duration_s > 0.0f)) return c.target;
  if (t_ns <= c.start_ns) return c.from;
  // Elapsed time in double from integer nanoseconds: exact for any realistic session length.
  const double elapsed_s = static_cast<double>(t_ns - c.start_ns) * 1e-9;
  const double u = elapsed_s / static_cast<double>(c.duration_s);
  if (u >= 1.0) return c.target;
  return c.from + (c.target - c.from) * ease(static_cast<float>(u));
}

void retarget(AuChannel& c, float target, std::int64_t t_ns, float onset_s, float offset_s) {
  if (target == c.target) return;
  const float now = evaluate(c, t_ns);
  c.from = now;
  c.target = target;
  c.start_ns = t_ns;
  c.duration_s = target > now ? onset_s : offset_s;
}

float blink_value(const BlinkShape& shape, double t) {
  if (t < 0.0) return 0.0f;
  const double close = shape.close_s, hold = shape.hold_s, open = shape.open_s;
  if (t < close) return ease(static_cast<float>(t / close));
  if (t < close + hold) return 1.0f;
  if (t < close + hold + open) return 1.0f - ease(static_cast<float>((t - close - hold) / open));
  return 0.0f;
}

}  // namespace xf::facs
