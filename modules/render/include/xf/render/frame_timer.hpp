#pragma once
// FrameTimer: wall-clock time between a window's frames, and a smoothed frame rate for its panel.
// Interactive loops only: simulation time comes from the world's fixed clock, never from here.
#include <algorithm>
#include <chrono>

namespace xf::render {

class FrameTimer {
 public:
  // Seconds since the previous call (or since construction), and updates the frame rate.
  double tick() {
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    const double rate = 1.0 / std::max(dt, 1e-6);
    fps_ = fps_ == 0.0 ? rate : 0.9 * fps_ + 0.1 * rate;  // exponential smoothing over ~10 frames
    return dt;
  }
  [[nodiscard]] double fps() const { return fps_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  double fps_ = 0.0;
};

}  // namespace xf::render
