# xf_surface_tests — drops on a moving face without a world: the collider, the on-skin step and
# constraint, grouping by face (on the ICT head where a mesh is needed).
if(TARGET xf::surface AND TARGET xf::assets)
  xf_add_test(xf_surface_tests SOURCES face_fixture.cpp collider_test.cpp drops_test.cpp by_face_test.cpp
    DEPS xf::surface xf::assets xf::math)
endif()
