#pragma once
// The ICT head, loaded once per test binary.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <xf/assets/loader.hpp>

namespace xf::facs::test {

inline std::shared_ptr<const FaceMesh> ict_head() {
  static const std::shared_ptr<const FaceMesh> mesh = [] {
    const LoadResult r = load_face(std::string(XF_TEST_ASSETS_DIR) + "/ict-facekit/ICTFaceModel_57targets_sparse.glb");
    if (!r.face) ADD_FAILURE() << "ICT head did not load: " << (r.error ? r.error->code + ": " + r.error->message : "");
    return r.face;
  }();
  return mesh;
}

}  // namespace xf::facs::test
