#pragma once
// FaceFrame: where the parts of a face are, found once per mesh at rest, so cameras, the sweat
// zone and the tests' pixel masks aim at the forehead, eyes and cheeks of any head. From the 68
// multi-PIE landmarks when the mesh has them, else from named regions, else from the bounding box
// (the front 60% of the box's depth, with the usual facial proportions).
#include <glm/glm.hpp>

#include <xf/assets/face_mesh.hpp>

namespace xf::render {

struct FaceFrame {
  glm::vec3 centre{0.0f};    // middle of the face (between the eyes and the mouth)
  float height = 0.2f;       // chin to hairline, metres
  float width = 0.15f;       // cheek to cheek, metres
  glm::vec3 forehead{0.0f};  // middle of the forehead, on the skin
  float forehead_half_width = 0.05f;
  float brow_y = 0.0f;       // top of the brows (the sweat zone starts above)
  float hairline_y = 0.1f;   // top of the forehead (the sweat zone ends below)
  glm::vec3 left_eye{0.0f};  // character's left (+X)
  glm::vec3 right_eye{0.0f};
  glm::vec3 left_cheek{0.0f};
  glm::vec3 right_cheek{0.0f};
  glm::vec3 nose_tip{0.0f};
  glm::vec3 mouth{0.0f};
  glm::vec3 chin{0.0f};
};

FaceFrame compute_face_frame(const FaceMesh& mesh);

}  // namespace xf::render
