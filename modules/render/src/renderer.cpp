#include "xf/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <glm/gtc/type_ptr.hpp>
#include <xf/math/smoothstep.hpp>

#include "face_paint.hpp"
#include "gl_util.hpp"
#include "props.hpp"
#include "shaders.hpp"
#include "skin_detail.hpp"
#include "xf/render/error.hpp"
#include "xf/render/materials.hpp"

namespace xf::render {
namespace {

enum Attribute : GLuint {
  a_position = 0,
  a_normal,
  a_skin_albedo,
  a_wetness,
  a_rest,
  a_sweat_zone,
  a_paint,
  a_eye,
  a_misc,
  a_wrinkle,
  a_fold,
  a_uv,  // TEXCOORD_0: uploaded only for heads that ship textures
  a_film_slope,
  attribute_count
};

glm::vec3 srgb_to_linear(glm::vec3 c) {
  const auto f = [](float x) { return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f); };
  return {f(c.r), f(c.g), f(c.b)};
}

constexpr std::size_t program_families = 3;
// Which specialised face program draws a surface: its code and varyings only.
shaders::FaceFamily program_family(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::skin:
      return shaders::FaceFamily::skin;
    case SurfaceKind::sclera:
    case SurfaceKind::iris:
      return shaders::FaceFamily::eye;
    default:
      return shaders::FaceFamily::other;
  }
}

// The textures one glTF material gives a draw group (indices into FaceMesh::textures, -1 none).
struct TextureSet {
  int base = -1, normal = -1, occlusion = -1;
  glm::vec4 base_factor{1.0f};
  float normal_scale = 1.0f, occlusion_strength = 1.0f;
  bool operator==(const TextureSet&) const = default;
};

struct DrawGroup {
  SurfaceKind kind = SurfaceKind::skin;
  GLsizei first_index = 0;  // in indices
  GLsizei index_count = 0;
  int textures = -1;  // index into GpuMesh::texture_sets; -1: drawn as painted (no textures)
};

// One mesh on the GPU: static attributes (material albedo, sweat coordinates and zone) uploaded
// once, dynamic ones (positions, normals, skin colour, wetness) streamed each frame.
struct GpuMesh {
  GLuint vao = 0;
  GLuint ebo = 0;
  std::array<GLuint, attribute_count> vbo{};
  std::size_t vertex_count = 0;
  std::size_t triangle_count = 0;
  std::vector<DrawGroup> groups;
  FaceFrame frame;
  float iris_radius = 0.006f;
  std::unique_ptr<SkinDetail> detail;
  std::vector<TextureSet> texture_sets;
  // One GL texture per FaceMesh texture and colour space, uploaded once (mipmapped); 0 = unused.
  std::vector<GLuint> srgb_textures, linear_textures;
};

// Which surfaces take a head's own textures: skin (blended with the spectral colour), teeth and
// the mouth. The eyes keep their painted iris (the pupil dilates), lashes their strands.
bool takes_textures(SurfaceKind kind) {
  return kind == SurfaceKind::skin || kind == SurfaceKind::teeth || kind == SurfaceKind::mouth;
}

bool usable_texture(const FaceMesh& mesh, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= mesh.textures.size()) return false;
  const FaceTexture& t = mesh.textures[static_cast<std::size_t>(index)];
  return t.width > 0 && t.height > 0 && t.width <= 16384 && t.height <= 16384 &&
         t.rgba8.size() == std::size_t{t.width} * t.height * 4u;
}

GLuint upload_texture(const FaceTexture& t, bool srgb) {
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Row 0 (the image's top) first: glTF UVs have their origin at the image's top-left, so they
  // sample this unflipped.
  glTexImage2D(GL_TEXTURE_2D, 0, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, static_cast<GLsizei>(t.width),
               static_cast<GLsizei>(t.height), 0, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba8.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  // REPEAT: UV tiles beyond [0, 1] (the ICT head's back of the head lies in u 1..2).
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return id;
}

// Per triangle, the texture set of its primitive (-1: none), filling gpu.texture_sets and
// uploading each texture it names once.
std::vector<int> texture_slots(const FaceMesh& mesh, const FacePaint& paint, GpuMesh& gpu) {
  std::vector<int> slots(mesh.triangles.size(), -1);
  if (mesh.textures.empty() || mesh.uvs.size() != mesh.rest_positions.size()) return slots;
  gpu.srgb_textures.assign(mesh.textures.size(), 0);
  gpu.linear_textures.assign(mesh.textures.size(), 0);
  const auto texture = [&](int index, bool srgb) {
    if (!usable_texture(mesh, index)) return -1;
    std::vector<GLuint>& ids = srgb ? gpu.srgb_textures : gpu.linear_textures;
    GLuint& id = ids[static_cast<std::size_t>(index)];
    if (id == 0) id = upload_texture(mesh.textures[static_cast<std::size_t>(index)], srgb);
    return index;
  };
  for (const FacePrimitive& p : mesh.primitives) {
    if (!takes_textures(surface_kind_for(p))) continue;
    TextureSet set;
    set.base = texture(p.base_color.texture, true);
    set.normal = texture(p.normal.texture, false);
    set.occlusion = texture(p.occlusion.texture, false);
    if (set.base < 0 && set.normal < 0 && set.occlusion < 0) continue;
    const auto finite = [](float x, float fallback) { return std::isfinite(x) ? x : fallback; };
    set.base_factor = glm::clamp(glm::vec4(finite(p.base_color_factor.r, 1.0f), finite(p.base_color_factor.g, 1.0f),
                                           finite(p.base_color_factor.b, 1.0f), 1.0f),
                                 0.0f, 1.0f);
    set.normal_scale = std::clamp(finite(p.normal.scale, 1.0f), -8.0f, 8.0f);
    set.occlusion_strength = std::clamp(finite(p.occlusion.scale, 1.0f), 0.0f, 1.0f);
    auto it = std::find(gpu.texture_sets.begin(), gpu.texture_sets.end(), set);
    if (it == gpu.texture_sets.end()) it = gpu.texture_sets.insert(gpu.texture_sets.end(), set);
    const int slot = static_cast<int>(it - gpu.texture_sets.begin());
    const std::size_t end = std::min<std::size_t>(slots.size(), std::size_t{p.first_triangle} + p.triangle_count);
    for (std::size_t t = p.first_triangle; t < end; ++t)
      if (takes_textures(paint.triangle_kinds[t])) slots[t] = slot;
  }
  return slots;
}

void upload(GLuint buffer, const void* data, std::size_t bytes, GLenum usage) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, usage);
}

void attribute(GLuint location, GLuint buffer, GLint components) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
}

GpuMesh make_gpu_mesh(const FaceMesh& mesh) {
  const std::size_t nv = mesh.rest_positions.size();
  if (nv == 0 || mesh.triangles.empty())
    throw RenderError("bad_mesh", "face mesh '" + mesh.name + "' has no vertices or triangles");
  if (mesh.rest_normals.size() != nv)
    throw RenderError("bad_mesh", "face mesh '" + mesh.name + "' has " + std::to_string(mesh.rest_normals.size()) +
                                      " normals for " + std::to_string(nv) + " vertices");
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t v : tri)
      if (v >= nv)
        throw RenderError("bad_mesh", "face mesh '" + mesh.name + "' has a triangle index past its vertices");

  GpuMesh gpu;
  gpu.vertex_count = nv;
  gpu.triangle_count = mesh.triangles.size();
  gpu.frame = compute_face_frame(mesh);
  const FacePaint paint = paint_face(mesh, gpu.frame);
  gpu.iris_radius = paint.iris_radius;
  gpu.detail = std::make_unique<SkinDetail>(mesh, paint);

  // Index buffer sorted by surface kind, then by the textures of the glTF material (painted first),
  // so each material is one draw call; hidden shells dropped. (Blended kinds, lashes and the tear
  // film, are drawn after the opaque ones.) A head without textures has one group per kind.
  const std::vector<int> slots = texture_slots(mesh, paint, gpu);
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.triangles.size() * 3);
  for (int k = 0; k <= static_cast<int>(SurfaceKind::mouth); ++k) {
    const auto kind = static_cast<SurfaceKind>(k);
    for (int slot = -1; slot < static_cast<int>(gpu.texture_sets.size()); ++slot) {
      DrawGroup group{kind, static_cast<GLsizei>(indices.size()), 0, slot};
      for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (paint.triangle_kinds[t] == kind && slots[t] == slot)
          indices.insert(indices.end(), mesh.triangles[t].begin(), mesh.triangles[t].end());
      group.index_count = static_cast<GLsizei>(indices.size()) - group.first_index;
      if (group.index_count > 0) gpu.groups.push_back(group);
    }
  }

  std::vector<glm::vec3> albedo(nv);
  for (std::size_t v = 0; v < nv; ++v) albedo[v] = default_material(paint.vertex_kinds[v]).albedo;
  const std::vector<float> zone = sweat_zone(mesh, paint, gpu.frame);
  std::vector<glm::vec3> misc(nv);
  for (std::size_t v = 0; v < nv; ++v) misc[v] = {paint.region[v], paint.curvature[v], gpu.detail->wide()[v]};

  glGenVertexArrays(1, &gpu.vao);
  glBindVertexArray(gpu.vao);
  glGenBuffers(static_cast<GLsizei>(gpu.vbo.size()), gpu.vbo.data());
  const auto buffer = [&](Attribute a, const void* data, std::size_t bytes, GLint components, GLenum usage) {
    upload(gpu.vbo[a], data, bytes, usage);
    attribute(a, gpu.vbo[a], components);
  };
  buffer(a_position, mesh.rest_positions.data(), nv * sizeof(glm::vec3), 3, GL_STREAM_DRAW);
  buffer(a_normal, mesh.rest_normals.data(), nv * sizeof(glm::vec3), 3, GL_STREAM_DRAW);
  buffer(a_skin_albedo, albedo.data(), nv * sizeof(glm::vec3), 3, GL_STREAM_DRAW);
  const std::vector<float> dry(nv, 0.0f);
  buffer(a_wetness, dry.data(), nv * sizeof(float), 1, GL_STREAM_DRAW);
  const std::vector<glm::vec3> flat(nv, glm::vec3(0.0f));
  buffer(a_film_slope, flat.data(), nv * sizeof(glm::vec3), 3, GL_STREAM_DRAW);
  buffer(a_rest, mesh.rest_positions.data(), nv * sizeof(glm::vec3), 3, GL_STATIC_DRAW);
  buffer(a_sweat_zone, zone.data(), nv * sizeof(float), 1, GL_STATIC_DRAW);
  buffer(a_paint, paint.layers.data(), nv * sizeof(glm::vec4), 4, GL_STATIC_DRAW);
  buffer(a_eye, paint.eye.data(), nv * sizeof(glm::vec4), 4, GL_STATIC_DRAW);
  buffer(a_misc, misc.data(), nv * sizeof(glm::vec3), 3, GL_STATIC_DRAW);
  buffer(a_wrinkle, gpu.detail->wrinkles().data(), nv * sizeof(glm::vec4), 4, GL_STREAM_DRAW);
  buffer(a_fold, gpu.detail->folds().data(), nv * sizeof(float), 1, GL_STREAM_DRAW);
  if (!gpu.texture_sets.empty()) buffer(a_uv, mesh.uvs.data(), nv * sizeof(glm::vec2), 2, GL_STATIC_DRAW);
  glGenBuffers(1, &gpu.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  gl::check("uploading face mesh");
  return gpu;
}

void destroy(GpuMesh& gpu) {
  for (const std::vector<GLuint>* ids : {&gpu.srgb_textures, &gpu.linear_textures})
    for (GLuint id : *ids)
      if (id != 0) glDeleteTextures(1, &id);
  glDeleteBuffers(static_cast<GLsizei>(gpu.vbo.size()), gpu.vbo.data());
  glDeleteBuffers(1, &gpu.ebo);
  glDeleteVertexArrays(1, &gpu.vao);
}

void stream(GLuint buffer, const void* data, std::size_t bytes) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  // Orphan then fill: the driver need not wait for the previous frame's draw.
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

struct Target {
  GLuint fbo = 0, colour = 0, depth = 0;  // colour: texture or renderbuffer
};

}  // namespace

struct Renderer::Impl {
  int width = 0, height = 0, samples = 0, requested_samples = 4;
  std::array<GLuint, program_families> face_programs{};  // skin, eyes, the rest (shaders.hpp)
  // The same with the head's own textures (skin and the rest), compiled when a textured head is
  // first drawn.
  std::array<GLuint, program_families> textured_programs{};
  GLuint droplet_program = 0, post_program = 0;
  GLuint sweat_texture = 0, preintegrated_texture = 0, noise_texture = 0;
  GLuint quad_vao = 0, quad_vbo = 0, instance_vbo = 0, empty_vao = 0;
  Target msaa, resolved, scene_copy, output, ids;
  std::map<const FaceMesh*, GpuMesh> meshes;
  FrameStats stats;
  bool has_ids = false;
  std::unique_ptr<PropPass> props;  // created on the first frame with props

  void create_targets();
  void destroy_targets();
  GpuMesh& gpu_mesh(const FaceMesh& mesh) {
    auto it = meshes.find(&mesh);
    if (it == meshes.end()) it = meshes.emplace(&mesh, make_gpu_mesh(mesh)).first;
    return it->second;
  }
  enum class Pass { opaque, transparent, ids };
  void draw_face(const FaceInstance& face, const glm::mat4& view_proj, const glm::vec3& eye, const LightRig& rig,
                 Pass pass);
  void draw_droplets(const FrameDesc& frame, const glm::mat4& view, const glm::mat4& proj, bool ids_pass);
  void draw_ids(const FrameDesc& frame, const glm::mat4& view, const glm::mat4& proj);
};

void Renderer::Impl::create_targets() {
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = std::clamp(requested_samples, 0, max_samples);
  if (samples == 1) samples = 0;
  // MSAA target: linear half-float colour + depth, as renderbuffers.
  glGenFramebuffers(1, &msaa.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa.fbo);
  glGenRenderbuffers(1, &msaa.colour);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa.colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA16F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa.colour);
  glGenRenderbuffers(1, &msaa.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa.depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa.depth);
  gl::check_framebuffer("MSAA target");
  const auto texture_target = [&](Target& t, GLenum internal, GLenum type) {
    glGenFramebuffers(1, &t.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glGenTextures(1, &t.colour);
    glBindTexture(GL_TEXTURE_2D, t.colour);
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal), width, height, 0, GL_RGBA, type, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.colour, 0);
    gl::check_framebuffer("resolve target");
  };
  texture_target(resolved, GL_RGBA16F, GL_HALF_FLOAT);
  texture_target(scene_copy, GL_RGBA16F, GL_HALF_FLOAT);
  texture_target(output, GL_RGBA8, GL_UNSIGNED_BYTE);
  // The ids image: one sample per pixel (no blending of ids), its own depth.
  texture_target(ids, GL_RGBA8, GL_UNSIGNED_BYTE);
  glGenRenderbuffers(1, &ids.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, ids.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ids.depth);
  gl::check_framebuffer("ids target");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::check("creating framebuffers");
}

void Renderer::Impl::destroy_targets() {
  glDeleteFramebuffers(1, &msaa.fbo);
  glDeleteRenderbuffers(1, &msaa.colour);
  glDeleteRenderbuffers(1, &msaa.depth);
  glDeleteRenderbuffers(1, &ids.depth);
  for (Target* t : {&resolved, &scene_copy, &output, &ids}) {
    glDeleteFramebuffers(1, &t->fbo);
    glDeleteTextures(1, &t->colour);
  }
  msaa = resolved = scene_copy = output = ids = Target{};
}

void Renderer::Impl::draw_face(const FaceInstance& face, const glm::mat4& view_proj, const glm::vec3& eye,
                               const LightRig& rig, Pass pass) {
  const FaceMesh& mesh = *face.mesh;
  GpuMesh& gpu = gpu_mesh(mesh);
  glBindVertexArray(gpu.vao);
  if (pass == Pass::opaque) {
    // Stream this frame's geometry and per-vertex inputs (rest pose where a span is empty), and the
    // wrinkles and folds of this pose.
    const auto& positions = face.positions.empty() ? std::span<const glm::vec3>(mesh.rest_positions) : face.positions;
    const auto& normals = face.normals.empty() ? std::span<const glm::vec3>(mesh.rest_normals) : face.normals;
    stream(gpu.vbo[a_position], positions.data(), gpu.vertex_count * sizeof(glm::vec3));
    stream(gpu.vbo[a_normal], normals.data(), gpu.vertex_count * sizeof(glm::vec3));
    if (!face.skin_albedo.empty())
      stream(gpu.vbo[a_skin_albedo], face.skin_albedo.data(), gpu.vertex_count * sizeof(glm::vec3));
    if (face.wetness.empty()) {
      glDisableVertexAttribArray(a_wetness);
      glVertexAttrib1f(a_wetness, 0.0f);
      glDisableVertexAttribArray(a_film_slope);
      glVertexAttrib3f(a_film_slope, 0.0f, 0.0f, 0.0f);
    } else {
      glEnableVertexAttribArray(a_wetness);
      stream(gpu.vbo[a_wetness], face.wetness.data(), gpu.vertex_count * sizeof(float));
      glEnableVertexAttribArray(a_film_slope);
      stream(gpu.vbo[a_film_slope], gpu.detail->film_slope(face.wetness).data(), gpu.vertex_count * sizeof(glm::vec3));
    }
    gpu.detail->update(positions, normals);
    stream(gpu.vbo[a_wrinkle], gpu.detail->wrinkles().data(), gpu.vertex_count * sizeof(glm::vec4));
    stream(gpu.vbo[a_fold], gpu.detail->folds().data(), gpu.vertex_count * sizeof(float));
    stats.triangles += gpu.triangle_count;
  }
  // Texture sweat: bead map coverage and the sliding decals at this time.
  const TextureSweat& sweat = face.texture_sweat;
  const float intensity = std::isfinite(sweat.intensity) ? std::clamp(sweat.intensity, 0.0f, 1.0f) : 0.0f;
  const std::vector<SweatDecal> decals = sweat_decals(sweat, gpu.frame);
  std::array<glm::vec4, shaders::max_decals> decal_data{};
  std::array<float, shaders::max_decals> decal_fade{};
  const std::size_t decal_count = std::min<std::size_t>(decals.size(), shaders::max_decals);
  for (std::size_t i = 0; i < decal_count; ++i) {
    decal_data[i] = {decals[i].head, decals[i].tail.y, decals[i].radius};
    decal_fade[i] = decals[i].fade;
  }
  if (pass == Pass::opaque) stats.sweat_decals += decal_count;
  const float tear = std::isfinite(face.tear_film) ? std::clamp(face.tear_film, 0.0f, 1.0f) : 0.0f;
  // The face's uniforms, set on each of the face programs the groups use.
  const auto set_face_uniforms = [&](GLuint p) {
    glUniform1i(gl::uniform(p, "u_ids"), pass == Pass::ids ? 1 : 0);
    glUniformMatrix4fv(gl::uniform(p, "u_model"), 1, GL_FALSE, glm::value_ptr(face.face_to_world));
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(face.face_to_world)));
    glUniformMatrix3fv(gl::uniform(p, "u_normal_matrix"), 1, GL_FALSE, glm::value_ptr(normal_matrix));
    const glm::mat3 rotation = glm::mat3(face.face_to_world);
    glUniformMatrix3fv(gl::uniform(p, "u_model_rotation"), 1, GL_FALSE, glm::value_ptr(rotation));
    glUniformMatrix4fv(gl::uniform(p, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(gl::uniform(p, "u_eye"), 1, glm::value_ptr(eye));
    const glm::vec3 face_x = glm::normalize(glm::mat3(face.face_to_world) * glm::vec3(1, 0, 0));
    glUniform3fv(gl::uniform(p, "u_face_x"), 1, glm::value_ptr(face_x));
    glUniform1i(gl::uniform(p, "u_has_skin_albedo"), face.skin_albedo.empty() ? 0 : 1);
    const glm::vec3 rest = face.skin_rest_albedo;
    const bool rest_known = std::isfinite(rest.r) && std::isfinite(rest.g) && std::isfinite(rest.b) && rest.g > 0.0f;
    const glm::vec3 skin_rest = rest_known ? glm::clamp(rest, 0.0f, 1.0f) : glm::vec3(0.0f);
    glUniform3fv(gl::uniform(p, "u_skin_rest"), 1, glm::value_ptr(skin_rest));
    // Lashes soak up the tear film: wet from a brimming film, dry at the resting one.
    glUniform1f(gl::uniform(p, "u_lash_wet"), smoothstep(0.05f, 0.6f, tear));
    // Eyes: the pupil's radius from its dilation (2–7.6 mm across on an adult iris), scaled to this
    // head's iris, and the sclera's redness.
    const float dilation = std::isfinite(face.pupil_dilation) ? std::clamp(face.pupil_dilation, 0.0f, 1.0f) : 0.35f;
    const float iris_scale = gpu.iris_radius / 0.0059f;
    glUniform1f(gl::uniform(p, "u_iris_radius"), gpu.iris_radius);
    glUniform1f(gl::uniform(p, "u_pupil_radius"), iris_scale * (0.001f + 0.0028f * dilation));
    glUniform1f(gl::uniform(p, "u_sclera_red"),
                std::isfinite(face.sclera_redness) ? std::clamp(face.sclera_redness, 0.0f, 1.0f) : 0.0f);
    glUniform1f(gl::uniform(p, "u_max_curvature"), preintegrated_max_curvature_per_m);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, preintegrated_texture);
    glUniform1i(gl::uniform(p, "u_preintegrated"), 1);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, noise_texture);
    glUniform1i(gl::uniform(p, "u_noise"), 2);

    glUniform1f(gl::uniform(p, "u_sweat_intensity"), intensity);
    glUniform1f(gl::uniform(p, "u_sweat_sheen"),
                std::isfinite(face.sweat_sheen) ? std::clamp(face.sweat_sheen, 0.0f, 1.0f) : 0.0f);
    glUniform1f(gl::uniform(p, "u_sweat_middle"), sweat_pattern_middle_weight(sweat.pattern));
    glUniform2f(gl::uniform(p, "u_sweat_centre"), gpu.frame.centre.x, gpu.frame.forehead_half_width);
    glUniform1f(gl::uniform(p, "u_sweat_tile"), 0.03f);
    glUniform1i(gl::uniform(p, "u_decal_count"), static_cast<GLint>(decal_count));
    glUniform4fv(gl::uniform(p, "u_decals"), shaders::max_decals, glm::value_ptr(decal_data[0]));
    glUniform1fv(gl::uniform(p, "u_decal_fade"), shaders::max_decals, decal_fade.data());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, sweat_texture);
    glUniform1i(gl::uniform(p, "u_sweat_map"), 0);
    gl::set_lights(p, rig);
  };
  const float oil = std::isfinite(face.oiliness) ? face.oiliness : 0.3f;
  GLuint p = 0;
  const auto use = [&](SurfaceKind kind, bool textured) {
    const auto family = static_cast<std::size_t>(program_family(kind));
    GLuint& program = textured ? textured_programs[family] : face_programs[family];
    if (program == 0) {
      const auto f = static_cast<shaders::FaceFamily>(family);
      program = gl::make_program(shaders::textured_face_family_names[family], shaders::face_vertex(true).c_str(),
                                 shaders::face_fragment(f, true).c_str());
    }
    if (program == p) return;
    p = program;
    glUseProgram(p);
    set_face_uniforms(p);
  };
  for (const DrawGroup& g : gpu.groups) {
    const bool transparent = default_material(g.kind).opacity < 1.0f;
    if (pass != Pass::ids && transparent != (pass == Pass::transparent)) continue;
    const TextureSet* textures = g.textures >= 0 ? &gpu.texture_sets[static_cast<std::size_t>(g.textures)] : nullptr;
    use(g.kind, textures != nullptr);
    if (textures != nullptr) {
      const auto bind = [&](int unit, const char* sampler, const char* has, int index, bool srgb) {
        glUniform1i(gl::uniform(p, has), index >= 0 ? 1 : 0);
        glUniform1i(gl::uniform(p, sampler), unit);
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
        const std::vector<GLuint>& uploaded = srgb ? gpu.srgb_textures : gpu.linear_textures;
        glBindTexture(GL_TEXTURE_2D, index >= 0 ? uploaded[static_cast<std::size_t>(index)] : 0);
      };
      bind(3, "u_base_map", "u_has_base_map", textures->base, true);
      bind(4, "u_normal_map", "u_has_normal_map", textures->normal, false);
      bind(5, "u_occlusion_map", "u_has_occlusion_map", textures->occlusion, false);
      glUniform4fv(gl::uniform(p, "u_base_factor"), 1, glm::value_ptr(textures->base_factor));
      glUniform1f(gl::uniform(p, "u_normal_scale"), textures->normal_scale);
      glUniform1f(gl::uniform(p, "u_occlusion_strength"), textures->occlusion_strength);
    }
    SurfaceMaterial m = default_material(g.kind);
    float inflate = 0.0f;
    if (g.kind == SurfaceKind::skin) {
      const SkinSpecular s = skin_specular(oil);
      m.roughness = s.roughness;
      m.specular = s.scale;
    } else if (g.kind == SurfaceKind::tear_film) {
      // A brimming eye: the meniscus swells (up to ~1 mm proud of the lid margin) and turns glassy.
      m.opacity = m.opacity + 0.15f * tear;
      m.reflection = m.reflection + 0.8f * tear;
      inflate = 0.001f * tear;
    }
    glUniform1i(gl::uniform(p, "u_kind"), static_cast<GLint>(g.kind));
    glUniform3fv(gl::uniform(p, "u_wrap"), 1, glm::value_ptr(m.wrap));
    glUniform3fv(gl::uniform(p, "u_albedo"), 1, glm::value_ptr(m.albedo));
    glUniform1f(gl::uniform(p, "u_roughness"), m.roughness);
    glUniform1f(gl::uniform(p, "u_specular"), m.specular);
    glUniform1f(gl::uniform(p, "u_f0"), m.f0);
    glUniform1f(gl::uniform(p, "u_reflection"), m.reflection);
    glUniform1f(gl::uniform(p, "u_opacity"), m.opacity);
    glUniform1f(gl::uniform(p, "u_inflate"), inflate);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<std::uintptr_t>(g.first_index) * sizeof(std::uint32_t)));
  }
  // The clear corneas of the eyeball shells, blended over the irises they were cut away from.
  if (pass == Pass::transparent)
    for (const DrawGroup& g : gpu.groups) {
      if (g.kind != SurfaceKind::sclera) continue;
      use(g.kind, false);
      glUniform1i(gl::uniform(p, "u_cornea"), 1);
      glUniform1f(gl::uniform(p, "u_inflate"), 0.0f);
      glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<std::uintptr_t>(g.first_index) * sizeof(std::uint32_t)));
      glUniform1i(gl::uniform(p, "u_cornea"), 0);
    }
  glBindVertexArray(0);
}

void Renderer::Impl::draw_droplets(const FrameDesc& frame, const glm::mat4& view, const glm::mat4& proj,
                                   bool ids_pass) {
  std::vector<glm::vec4> spheres;
  spheres.reserve(frame.droplets.size());
  for (const Droplet& d : frame.droplets) {
    if (!std::isfinite(d.position.x) || !std::isfinite(d.position.y) || !std::isfinite(d.position.z)) continue;
    if (!(d.radius > 0.0f) || !std::isfinite(d.radius)) continue;
    spheres.emplace_back(d.position, d.radius);
  }
  if (!ids_pass) stats.droplets = spheres.size();
  if (spheres.empty()) return;
  if (!ids_pass) {
    // The droplets refract what is behind them: resolve the frame so far into the scene copy.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scene_copy.fbo);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa.fbo);
  }

  const GLuint p = droplet_program;
  glUseProgram(p);
  glUniform1i(gl::uniform(p, "u_ids"), ids_pass ? 1 : 0);
  glUniformMatrix4fv(gl::uniform(p, "u_view"), 1, GL_FALSE, glm::value_ptr(view));
  glUniformMatrix4fv(gl::uniform(p, "u_proj"), 1, GL_FALSE, glm::value_ptr(proj));
  const glm::mat3 view_to_world = glm::transpose(glm::mat3(view));
  glUniformMatrix3fv(gl::uniform(p, "u_view_to_world"), 1, GL_FALSE, glm::value_ptr(view_to_world));
  glUniform2f(gl::uniform(p, "u_viewport"), static_cast<float>(width), static_cast<float>(height));
  const glm::vec3 top = srgb_to_linear(frame.background_top), bottom = srgb_to_linear(frame.background_bottom);
  glUniform3fv(gl::uniform(p, "u_bg_top"), 1, glm::value_ptr(top));
  glUniform3fv(gl::uniform(p, "u_bg_bottom"), 1, glm::value_ptr(bottom));
  gl::set_lights(p, frame.lights);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, scene_copy.colour);
  glUniform1i(gl::uniform(p, "u_scene"), 0);
  glBindVertexArray(quad_vao);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(spheres.size() * sizeof(glm::vec4)), spheres.data(),
               GL_STREAM_DRAW);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(spheres.size()));
  glBindVertexArray(0);
}

// The ids image: every face's surfaces opaque (material, region), then the droplets writing only
// the blue channel where they cover a pixel in front of the skin.
void Renderer::Impl::draw_ids(const FrameDesc& frame, const glm::mat4& view, const glm::mat4& proj) {
  glBindFramebuffer(GL_FRAMEBUFFER, ids.fbo);
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_MULTISAMPLE);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const glm::mat4 view_proj = proj * view;
  if (props) props->draw(frame.props, frame.lamp, frame.lights, view_proj, frame.camera.eye, true);
  for (const FaceInstance& f : frame.faces) draw_face(f, view_proj, frame.camera.eye, frame.lights, Pass::ids);
  glColorMask(GL_FALSE, GL_FALSE, GL_TRUE, GL_FALSE);
  draw_droplets(frame, view, proj, true);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  if (epoxy_gl_version() < 33)
    throw RenderError("no_gl33",
                      "xf::render::Renderer needs a current OpenGL 3.3 core context (create a GlContext first)");
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 || options.height > 16384)
    throw RenderError("bad_size", "frame size must be between 1x1 and 16384x16384, got " +
                                      std::to_string(options.width) + "x" + std::to_string(options.height));
  Impl& s = *impl_;
  s.width = options.width;
  s.height = options.height;
  s.requested_samples = options.msaa_samples;
  for (std::size_t f = 0; f < program_families; ++f)
    s.face_programs[f] = gl::make_program(shaders::face_family_names[f], shaders::face_vertex().c_str(),
                                          shaders::face_fragment(static_cast<shaders::FaceFamily>(f)).c_str());
  s.droplet_program = gl::make_program("droplet", shaders::droplet_vertex, shaders::droplet_fragment);
  s.post_program = gl::make_program("post", shaders::post_vertex, shaders::post_fragment);

  const SweatNormalMap map = make_sweat_normal_map();
  glGenTextures(1, &s.sweat_texture);
  glBindTexture(GL_TEXTURE_2D, s.sweat_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, map.size, map.size, 0, GL_RGBA, GL_UNSIGNED_BYTE, map.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);

  constexpr int preintegrated_size = 32;
  const std::vector<float> table = preintegrated_skin_table(preintegrated_size);
  glGenTextures(1, &s.preintegrated_texture);
  glBindTexture(GL_TEXTURE_2D, s.preintegrated_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB16F, preintegrated_size, preintegrated_size, 0, GL_RGB, GL_FLOAT, table.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  const std::vector<std::uint8_t> noise = xf::render::noise_texture();
  glGenTextures(1, &s.noise_texture);
  glBindTexture(GL_TEXTURE_2D, s.noise_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, noise_texture_size, noise_texture_size, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               noise.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);

  const std::array<glm::vec2, 4> corners{glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(-1, 1), glm::vec2(1, 1)};
  glGenVertexArrays(1, &s.quad_vao);
  glBindVertexArray(s.quad_vao);
  glGenBuffers(1, &s.quad_vbo);
  upload(s.quad_vbo, corners.data(), sizeof corners, GL_STATIC_DRAW);
  attribute(0, s.quad_vbo, 2);
  glGenBuffers(1, &s.instance_vbo);
  attribute(1, s.instance_vbo, 4);
  glVertexAttribDivisor(1, 1);
  glBindVertexArray(0);
  glGenVertexArrays(1, &s.empty_vao);
  s.create_targets();
  gl::check("creating the renderer");
}

Renderer::~Renderer() {
  if (!impl_) return;
  Impl& s = *impl_;
  for (auto& [mesh, gpu] : s.meshes) destroy(gpu);
  s.destroy_targets();
  for (GLuint program : s.face_programs) glDeleteProgram(program);
  for (GLuint program : s.textured_programs)
    if (program != 0) glDeleteProgram(program);
  glDeleteProgram(s.droplet_program);
  glDeleteProgram(s.post_program);
  glDeleteTextures(1, &s.sweat_texture);
  glDeleteTextures(1, &s.preintegrated_texture);
  glDeleteTextures(1, &s.noise_texture);
  glDeleteBuffers(1, &s.quad_vbo);
  glDeleteBuffers(1, &s.instance_vbo);
  glDeleteVertexArrays(1, &s.quad_vao);
  glDeleteVertexArrays(1, &s.empty_vao);
}

void Renderer::resize(int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw RenderError("bad_size", "frame size must be between 1x1 and 16384x16384, got " + std::to_string(width) + "x" +
                                      std::to_string(height));
  if (width == impl_->width && height == impl_->height) return;
  impl_->destroy_targets();
  impl_->width = width;
  impl_->height = height;
  impl_->create_targets();
}

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
const FrameStats& Renderer::stats() const { return impl_->stats; }
const FaceFrame& Renderer::face_frame(const FaceMesh& mesh) { return impl_->gpu_mesh(mesh).frame; }

void Renderer::render(const FrameDesc& frame) {
  Impl& s = *impl_;
  for (const FaceInstance& f : frame.faces) {
    if (f.mesh == nullptr) throw RenderError("bad_face", "a face to render has no mesh");
    const std::size_t nv = f.mesh->rest_positions.size();
    const auto check_span = [&](std::size_t size, const char* what) {
      if (size != 0 && size != nv)
        throw RenderError("bad_face", std::string("face '") + f.mesh->name + "' has " + std::to_string(size) + " " +
                                          what + " for " + std::to_string(nv) + " vertices");
    };
    check_span(f.positions.size(), "positions");
    check_span(f.normals.size(), "normals");
    check_span(f.skin_albedo.size(), "skin colours");
    check_span(f.wetness.size(), "wetness values");
  }
  s.stats = FrameStats{};
  s.stats.msaa_samples = s.samples;
  const float aspect = static_cast<float>(s.width) / static_cast<float>(s.height);
  const glm::mat4 view = frame.camera.view();
  const glm::mat4 proj = frame.camera.projection(aspect);
  const glm::mat4 view_proj = proj * view;

  glBindFramebuffer(GL_FRAMEBUFFER, s.msaa.fbo);
  glViewport(0, 0, s.width, s.height);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);  // the heads' windings are not all consistent; shading is two-sided
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);  // alpha 0 = background; the post pass draws it
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (s.samples > 0) glEnable(GL_MULTISAMPLE);

  for (const FaceInstance& f : frame.faces)
    s.draw_face(f, view_proj, frame.camera.eye, frame.lights, Impl::Pass::opaque);
  // The room (props.cpp), after the faces so the depth test skips what they hide.
  if (!frame.props.empty() && !s.props) s.props = std::make_unique<PropPass>();
  if (s.props) s.props->draw(frame.props, frame.lamp, frame.lights, view_proj, frame.camera.eye, false);
  // The tear film, blended (premultiplied) over the opaque surfaces, depth-tested but not written.
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (const FaceInstance& f : frame.faces)
    s.draw_face(f, view_proj, frame.camera.eye, frame.lights, Impl::Pass::transparent);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);

  s.draw_droplets(frame, view, proj, false);

  // Resolve the samples, then encode to sRGB over the background into the 8-bit output.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, s.msaa.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, s.resolved.fbo);
  glBlitFramebuffer(0, 0, s.width, s.height, 0, 0, s.width, s.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, s.output.fbo);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(s.post_program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, s.resolved.colour);
  glUniform1i(gl::uniform(s.post_program, "u_frame"), 0);
  glUniform1f(gl::uniform(s.post_program, "u_exposure"),
              std::isfinite(frame.exposure) ? std::max(frame.exposure, 0.0f) : 1.0f);
  const glm::vec3 top = srgb_to_linear(frame.background_top), bottom = srgb_to_linear(frame.background_bottom);
  glUniform3fv(gl::uniform(s.post_program, "u_bg_top"), 1, glm::value_ptr(top));
  glUniform3fv(gl::uniform(s.post_program, "u_bg_bottom"), 1, glm::value_ptr(bottom));
  glBindVertexArray(s.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  s.has_ids = frame.ids;
  if (frame.ids) s.draw_ids(frame, view, proj);
  gl::check("rendering a frame");
}

namespace {
// A target's pixels, top row first (GL's rows run bottom-up; images and PNG top-down).
Image read_target(GLuint fbo, int width, int height) {
  Image image(width, height);
  std::vector<std::uint8_t> rows(image.rgba.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl::check("reading a frame back");
  const std::size_t stride = static_cast<std::size_t>(width) * 4u;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.data() + static_cast<std::size_t>(height - 1 - y) * stride, stride,
                image.rgba.data() + static_cast<std::size_t>(y) * stride);
  return image;
}
}  // namespace

Image Renderer::read_pixels() const { return read_target(impl_->output.fbo, impl_->width, impl_->height); }

Image Renderer::read_ids() const {
  if (!impl_->has_ids) throw RenderError("no_ids", "the last frame was rendered without ids (set FrameDesc::ids)");
  return read_target(impl_->ids.fbo, impl_->width, impl_->height);
}

void Renderer::present(int framebuffer_width, int framebuffer_height) const {
  const Impl& s = *impl_;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, s.output.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glViewport(0, 0, framebuffer_width, framebuffer_height);
  // Letterbox: keep the frame's aspect inside the window.
  const float sx = static_cast<float>(framebuffer_width) / static_cast<float>(s.width);
  const float sy = static_cast<float>(framebuffer_height) / static_cast<float>(s.height);
  const float scale = std::min(sx, sy);
  const int w = static_cast<int>(static_cast<float>(s.width) * scale),
            h = static_cast<int>(static_cast<float>(s.height) * scale);
  const int x0 = (framebuffer_width - w) / 2, y0 = (framebuffer_height - h) / 2;
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glBlitFramebuffer(0, 0, s.width, s.height, x0, y0, x0 + w, y0 + h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace xf::render
