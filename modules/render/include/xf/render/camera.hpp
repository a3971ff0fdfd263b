#pragma once
// Cameras: the four presets the issue asks for (front, three-quarter, forehead close-up, eye and
// cheek close-up), framed from the face's own landmarks so they fit any head, and an orbit camera
// for the viewer. Face space: metres, +Y up, the face looking down +Z, character's left = +X.
#include <array>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>

#include "xf/render/face_frame.hpp"

namespace xf::render {

enum class CameraPreset : unsigned char { front, three_quarter, forehead, eye_cheek };
inline constexpr std::array<CameraPreset, 4> all_camera_presets{CameraPreset::front, CameraPreset::three_quarter,
                                                                CameraPreset::forehead, CameraPreset::eye_cheek};
std::string_view camera_preset_name(CameraPreset preset);
// Accepts the names above and the CLI spellings "three-quarter", "eye-cheek".
std::optional<CameraPreset> parse_camera_preset(std::string_view name);

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 1.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 25.0f;
  float near_plane = 0.01f;
  float far_plane = 5.0f;

  [[nodiscard]] glm::mat4 view() const;
  [[nodiscard]] glm::mat4 projection(float aspect) const;
};

// A preset framed on `frame` (in face space), then carried into world space by `face_to_world`.
// `aspect` is width / height: the close-ups keep their subject in frame on tall or wide images.
Camera preset_camera(CameraPreset preset, const FaceFrame& frame, float aspect,
                     const glm::mat4& face_to_world = glm::mat4(1.0f));

// Orbit camera for the viewer: yaw/pitch around a target at a distance.
struct OrbitCamera {
  glm::vec3 target{0.0f};
  float distance = 0.6f;
  float yaw_degrees = 0.0f;    // 0 = in front of the face (+Z), positive towards the character's left
  float pitch_degrees = 0.0f;  // positive = from above
  float fov_y_degrees = 25.0f;

  [[nodiscard]] Camera camera() const;
  static OrbitCamera around(const FaceFrame& frame);
};

}  // namespace xf::render
