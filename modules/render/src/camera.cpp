#include "xf/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace xf::render {
namespace {

constexpr float degrees_to_radians = 3.14159265358979f / 180.0f;

glm::vec3 direction_from(float yaw_degrees, float pitch_degrees) {
  const float yaw = yaw_degrees * degrees_to_radians, pitch = pitch_degrees * degrees_to_radians;
  return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
}

// Distance at which a view of half-height `half_height` and half-width `half_width` fits.
float fit_distance(float half_height, float half_width, float aspect, float fov_y_degrees) {
  const float needed = std::max(half_height, half_width / std::max(aspect, 1e-3f));
  return needed / std::tan(0.5f * fov_y_degrees * degrees_to_radians);
}

}  // namespace

std::string_view camera_preset_name(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::front:
      return "front";
    case CameraPreset::three_quarter:
      return "three_quarter";
    case CameraPreset::forehead:
      return "forehead";
    case CameraPreset::eye_cheek:
      return "eye_cheek";
  }
  return "front";
}

std::optional<CameraPreset> parse_camera_preset(std::string_view name) {
  if (name == "front") return CameraPreset::front;
  if (name == "three_quarter" || name == "three-quarter" || name == "3/4") return CameraPreset::three_quarter;
  if (name == "forehead") return CameraPreset::forehead;
  if (name == "eye_cheek" || name == "eye-cheek" || name == "eye-and-cheek") return CameraPreset::eye_cheek;
  return std::nullopt;
}

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(fov_y_degrees * degrees_to_radians, std::max(aspect, 1e-3f), near_plane, far_plane);
}

Camera preset_camera(CameraPreset preset, const FaceFrame& frame, float aspect, const glm::mat4& face_to_world) {
  Camera cam;
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
  float half_height = 0.0f, half_width = 0.0f;
  switch (preset) {
    case CameraPreset::front:
      cam.target = frame.centre;
      half_height = 0.5f * frame.height * 1.25f;
      half_width = 0.5f * frame.width * 1.25f;
      break;
    case CameraPreset::three_quarter:
      // 40° round towards the character's left: the left cheek and ear side face the camera.
      cam.target = frame.centre;
      direction = direction_from(40.0f, 5.0f);
      half_height = 0.5f * frame.height * 1.25f;
      half_width = 0.5f * frame.width * 1.15f;
      break;
    case CameraPreset::forehead: {
      // Slightly from above so the camera looks onto the forehead rather than along it.
      cam.target = frame.forehead;
      direction = direction_from(0.0f, 15.0f);
      const float zone = std::max(frame.hairline_y - frame.brow_y, 0.02f);
      half_height = 0.5f * zone * 1.4f;
      half_width = frame.forehead_half_width * 1.15f;
      break;
    }
    case CameraPreset::eye_cheek: {
      cam.target = 0.5f * (frame.left_eye + frame.left_cheek);
      direction = direction_from(20.0f, 0.0f);
      const float span = std::max(frame.left_eye.y - frame.left_cheek.y, 0.01f);
      half_height = 0.5f * (span + 0.05f) * 1.2f;
      half_width = 0.5f * (span + 0.06f) * 1.2f;
      break;
    }
  }
  const float distance = fit_distance(half_height, half_width, aspect, cam.fov_y_degrees);
  cam.eye = cam.target + direction * distance;
  cam.near_plane = std::max(0.2f * distance, 0.005f);
  cam.far_plane = distance * 6.0f + frame.height * 4.0f;
  // Into world space with the head's transform.
  cam.eye = glm::vec3(face_to_world * glm::vec4(cam.eye, 1.0f));
  cam.target = glm::vec3(face_to_world * glm::vec4(cam.target, 1.0f));
  cam.up = glm::normalize(glm::mat3(face_to_world) * glm::vec3(0.0f, 1.0f, 0.0f));
  return cam;
}

Camera OrbitCamera::camera() const {
  Camera cam;
  cam.target = target;
  cam.fov_y_degrees = fov_y_degrees;
  const float pitch = std::clamp(pitch_degrees, -85.0f, 85.0f);
  cam.eye = target + direction_from(yaw_degrees, pitch) * std::max(distance, 0.01f);
  cam.near_plane = std::max(0.05f * distance, 0.005f);
  cam.far_plane = distance * 10.0f + 1.0f;
  return cam;
}

OrbitCamera OrbitCamera::around(const FaceFrame& frame) {
  OrbitCamera orbit;
  orbit.target = frame.centre;
  orbit.distance =
      fit_distance(0.5f * frame.height * 1.3f, 0.5f * frame.width * 1.3f, 16.0f / 9.0f, orbit.fov_y_degrees);
  return orbit;
}

}  // namespace xf::render
