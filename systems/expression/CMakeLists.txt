# xf::system_expression — the `expression` stage: Emotion + AuPose -> AU envelopes -> morph weights
# -> deformed Face positions and normals. install_expression() registers it.
xf_add_system(expression
  SOURCES expression_system.cpp
  DEPS xf::facs xf::ecs xf::components)
