#pragma once
// A small procedural head for render tests that must not depend on the asset loader: an
// ellipsoid of skin with two eyeballs (sclera + iris caps), a tear-film strip under each eye and
// 68 landmarks placed where a face's would be. Face space: metres, +Y up, facing +Z.
#include <xf/assets/face_mesh.hpp>

namespace xf::render::testing {

FaceMesh make_procedural_face();

}  // namespace xf::render::testing
