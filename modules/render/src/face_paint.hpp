#pragma once
// What the renderer paints onto a face that ships without textures, found once per mesh at rest
// (internal to xf::render): which surface each triangle and vertex is, eyebrows and lip vermilion
// from the landmarks (or the brow regions), the eyeballs' own coordinates (iris, pupil, limbus),
// how deep inside the mouth a vertex lies, how far along a lash card, the region a vertex belongs
// to (for the ids image) and the skin's curvature (for pre-integrated scattering).
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include <xf/assets/face_mesh.hpp>

#include "xf/render/face_frame.hpp"
#include "xf/render/materials.hpp"

namespace xf::render {

struct FacePaint {
  std::vector<SurfaceKind> triangle_kinds;  // one per triangle
  std::vector<SurfaceKind> vertex_kinds;    // one per vertex (the kind of a triangle using it)
  // Per vertex: x brow hair density, y lip vermilion, z mouth-cavity openness (1 at the lips, →0
  // deep inside), w lash opacity (1 at the root, 0 at the tip).
  std::vector<glm::vec4> layers;
  // Per eyeball vertex: xy its offset from the eye's optical axis (metres, rest pose), z 1 on the
  // front half, w 0 not an eye, 1 an outer shell over an iris layer (clear cornea in front), 2 a
  // whole eyeball (sclera, iris and pupil painted on it), 3 the iris layer under a shell.
  std::vector<glm::vec4> eye;
  std::vector<float> region;     // 1 + index of the region with the largest weight (0: none)
  std::vector<float> curvature;  // 1/m, mean over the vertex's edges, rest pose
  float iris_radius = 0.006f;    // metres, the eyes' iris (from the eyeball size)
};

FacePaint paint_face(const FaceMesh& mesh, const FaceFrame& frame);

// The forehead sweat zone, 0..1 per vertex: the forehead regions where the asset names them, else
// the forward-facing skin between the brows and the hairline.
std::vector<float> sweat_zone(const FaceMesh& mesh, const FacePaint& paint, const FaceFrame& frame);

}  // namespace xf::render
