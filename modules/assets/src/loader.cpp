// load_face: validated document -> tinygltf model -> FaceMesh in face space (metres, +Y up).
#include <draco/compression/decode.h>
#include <tiny_gltf.h>
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <numeric>
#include <xf/assets/rig.hpp>
#include "detail.hpp"  // before tiny_gltf.h (see tinygltf_impl.cpp)

#include "accessor.hpp"
#include "build.hpp"
#include "detail.hpp"

namespace xf {
namespace detail {
namespace {

using nlohmann::json;

std::string prim_ptr(std::size_t m, std::size_t p) {
  return pointer_join(pointer_join(pointer_join("/meshes", m), "primitives"), p);
}

std::uint64_t triangles_for(int mode, std::uint64_t n) {
  switch (mode) {
    case TINYGLTF_MODE_TRIANGLES:
      return n / 3;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return n >= 3 ? n - 2 : 0;
    default:
      return 0;
  }
}

// ---- Draco ---------------------------------------------------------------------------------
// tinygltf 2.7's own Draco path (ParseDracoExtension) dereferences attribute ids without checking
// them, truncates indices to the accessor's width and ignores decode failures, so the extension
// is taken out of what tinygltf parses (document.cpp) and decoded here with libdraco directly.
struct DracoDecoded {
  std::map<std::string, FloatArray> attributes;
  std::vector<std::uint32_t> indices;
  bool has_indices = false;
};

DracoDecoded decode_draco(const tinygltf::Model& model, const DracoPrimitive& d) {
  const std::string ptr =
      pointer_join(pointer_join(prim_ptr(d.mesh, d.primitive), "extensions"), "KHR_draco_mesh_compression");
  const tinygltf::BufferView& view = model.bufferViews.at(d.buffer_view);
  const auto& data = model.buffers.at(static_cast<std::size_t>(view.buffer)).data;
  if (view.byteOffset + view.byteLength > data.size())
    fail(error_codes::out_of_bounds, "Draco bufferView past its buffer", ptr);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data.data() + view.byteOffset), view.byteLength);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH)
    fail(error_codes::draco_error,
         "Draco data is not a triangle mesh" + (type.ok() ? std::string() : ": " + type.status().error_msg_string()),
         ptr);
  draco::Decoder decoder;
  auto result = decoder.DecodeMeshFromBuffer(&buffer);
  if (!result.ok()) fail(error_codes::draco_error, "Draco decoding failed: " + result.status().error_msg_string(), ptr);
  const draco::Mesh& mesh = *result.value();
  if (mesh.num_points() > limits::max_face_vertices || mesh.num_faces() > limits::max_face_triangles)
    fail(error_codes::too_large,
         "Draco mesh has " + std::to_string(mesh.num_points()) + " points and " + std::to_string(mesh.num_faces()) +
             " faces, over the caps",
         ptr);
  charge((static_cast<std::uint64_t>(mesh.num_faces()) * 3 +
          static_cast<std::uint64_t>(mesh.num_points()) * 4 * d.attributes.size()) *
             sizeof(float),
         "the decoded Draco mesh", ptr);
  DracoDecoded out;
  out.has_indices = d.indices >= 0;
  out.indices.resize(static_cast<std::size_t>(mesh.num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) out.indices[f.value() * 3 + static_cast<std::size_t>(c)] = mesh.face(f)[c].value();
  for (const auto& [name, id] : d.attributes) {
    const std::string ap = pointer_join(pointer_join(ptr, "attributes"), name);
    const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
    if (!att) fail(error_codes::draco_error, "Draco data has no attribute with id " + std::to_string(id), ap);
    const int comps = att->num_components();
    if (comps < 1 || comps > 4)
      fail(error_codes::draco_error, "Draco attribute has " + std::to_string(comps) + " components", ap);
    FloatArray arr;
    arr.components = static_cast<std::size_t>(comps);
    arr.count = mesh.num_points();
    arr.values.resize(arr.count * arr.components);
    std::array<float, 4> v{};
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
      if (!att->ConvertValue<float>(att->mapped_index(i), static_cast<std::int8_t>(comps), v.data()))
        fail(error_codes::draco_error, "Draco attribute value cannot be read as float", ap);
      std::copy_n(v.begin(), comps, arr.values.begin() + static_cast<std::ptrdiff_t>(i.value() * arr.components));
    }
    out.attributes.emplace(name, std::move(arr));
  }
  return out;
}

// ---- scene info ------------------------------------------------------------------------------

std::vector<std::string> target_names_of(const json& doc_json, const tinygltf::Model& model, std::size_t m) {
  const tinygltf::Mesh& mesh = model.meshes[m];
  const std::size_t n = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
  std::vector<std::string> names;
  const json& jm = doc_json["meshes"][m];
  auto from = [&](const json* holder, const char* key) {
    if (!names.empty() || !holder || !holder->is_object() || !holder->contains(key)) return;
    const json& arr = (*holder)[key];
    if (!arr.is_array() || arr.size() != n) return;
    std::vector<std::string> out;
    for (const json& s : arr) {
      if (!s.is_string()) return;
      out.push_back(s.get<std::string>());
    }
    names = std::move(out);
  };
  // Where exporters put the names: mesh.extras.targetNames (Blender, three.js, the ICT file),
  // the first primitive's extras, or non-standard spellings.
  const json* extras = jm.contains("extras") ? &jm["extras"] : nullptr;
  from(extras, "targetNames");
  from(extras, "target_names");
  if (jm.contains("primitives") && !jm["primitives"].empty() && jm["primitives"][0].contains("extras"))
    from(&jm["primitives"][0]["extras"], "targetNames");
  from(&jm, "targetNames");
  if (names.empty() && n > 0) {
    // Some exporters name the POSITION accessor of each target instead.
    for (std::size_t t = 0; t < n; ++t) {
      std::string name;
      const auto& tm = mesh.primitives[0].targets[t];
      if (auto it = tm.find("POSITION");
          it != tm.end() && it->second >= 0 && static_cast<std::size_t>(it->second) < model.accessors.size())
        name = model.accessors[static_cast<std::size_t>(it->second)].name;
      names.push_back(name.empty() ? "target_" + std::to_string(t) : name);
    }
  }
  return names;
}

MaterialClass classify_material(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  auto has = [&](const char* w) { return name.find(w) != std::string::npos; };
  if (has("lacrimal") || has("tear") || has("caruncle")) return MaterialClass::lacrimal_fluid;
  if (has("lash")) return MaterialClass::lashes;
  if (has("teeth") || has("tooth")) return MaterialClass::teeth;
  // Transparent overlays around the eye (ICT's eye blend / occlusion shells) are not the eyeball.
  if (has("occlusion") || has("blend") || has("shadow") || has("gum") || has("tongue") || has("mouth"))
    return MaterialClass::other;
  if (has("sclera") || has("iris") || has("cornea") || has("pupil") || has("eyeball") || has("eye"))
    return MaterialClass::eye;
  if (has("skin") || has("face") || has("head") || has("body") || has("neck") || has("ear")) return MaterialClass::skin;
  return MaterialClass::other;
}

glm::dmat4 node_local(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3)
    m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) {
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    const double len = glm::length(q);
    if (len > 0.0) m = m * glm::mat4_cast(q / len);
  }
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

// World matrix of the first node (depth first, default scene first) that instances mesh m.
struct Placement {
  int node = -1;  // -1: the mesh is in no node (identity)
  glm::dmat4 world{1.0};
};

std::optional<Placement> mesh_transform(const tinygltf::Model& model, int m) {
  std::vector<int> roots;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
  if (scene >= 0 && static_cast<std::size_t>(scene) < model.scenes.size())
    roots = model.scenes[static_cast<std::size_t>(scene)].nodes;
  // Then every other root, so a mesh outside the default scene still gets its transform.
  std::vector<bool> is_child(model.nodes.size(), false);
  for (const auto& n : model.nodes)
    for (int c : n.children)
      if (c >= 0 && static_cast<std::size_t>(c) < model.nodes.size()) is_child[static_cast<std::size_t>(c)] = true;
  for (std::size_t i = 0; i < model.nodes.size(); ++i)
    if (!is_child[i]) roots.push_back(static_cast<int>(i));
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
  std::size_t visits = 0;
  while (!stack.empty()) {
    auto [ni, parent] = stack.back();
    stack.pop_back();
    if (ni < 0 || static_cast<std::size_t>(ni) >= model.nodes.size() || ++visits > 4 * model.nodes.size() + 16)
      continue;
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(ni)];
    const glm::dmat4 world = parent * node_local(node);
    if (node.mesh == m) return Placement{ni, world};
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
  }
  return std::nullopt;
}

void check_finite(const std::vector<float>& v, const std::string& ptr, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      fail(error_codes::non_finite, std::string(what) + " element " + std::to_string(i / 3) + " is not finite", ptr);
}

std::vector<std::uint32_t> triangulate(int mode, const std::vector<std::uint32_t>& idx) {
  std::vector<std::uint32_t> out;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    out.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(idx.size() / 3 * 3));
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (std::size_t i = 2; i < idx.size(); ++i) {
      // Every other triangle of a strip is flipped to keep one winding.
      if (i % 2 == 0)
        out.insert(out.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else
        out.insert(out.end(), {idx[i - 1], idx[i - 2], idx[i]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (std::size_t i = 2; i < idx.size(); ++i) out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
  }
  return out;
}

struct Built {
  std::shared_ptr<FaceMesh> face;
  std::vector<std::size_t> gltf_primitive;  // per FacePrimitive: its index in the glTF mesh
  std::vector<std::int64_t> original_index;
  std::vector<std::string> names;
};

Built build_face(const Document& doc, const tinygltf::Model& model, std::size_t m,
                 const std::vector<DracoDecoded*>& draco_of, const Placement& placement,
                 std::vector<std::string>& warnings) {
  const glm::dmat4& transform = placement.world;
  // Values finite in the file may overflow float once the node transform is applied (a scale of
  // 1e39 is a finite double): checked on the transformed values, naming the node.
  const std::string node_ptr =
      placement.node >= 0 ? pointer_join("/nodes", static_cast<std::size_t>(placement.node)) : "";
  auto check_transformed = [&](const glm::vec3& v, std::size_t element, const std::string& ptr, const char* what) {
    if (std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) return;
    fail(error_codes::non_finite,
         std::string(what) + " element " + std::to_string(element) + " (" + ptr +
             ") is not finite after the transform of node " + std::to_string(placement.node) +
             ": its matrix, translation, rotation or scale takes the value past float range",
         placement.node >= 0 ? node_ptr : ptr);
  };
  const tinygltf::Mesh& mesh = model.meshes[m];
  Built b;
  b.face = std::make_shared<FaceMesh>();
  FaceMesh& f = *b.face;
  f.name = mesh.name.empty() ? "mesh_" + std::to_string(m) : mesh.name;
  f.source_path = doc.path.string();
  b.names = target_names_of(doc.json, model, m);
  const std::size_t ntargets = b.names.size();
  f.morph_targets.resize(ntargets);
  for (std::size_t t = 0; t < ntargets; ++t) {
    f.morph_targets[t].name = b.names[t];
    if (t < mesh.weights.size() && std::isfinite(mesh.weights[t]))
      f.morph_targets[t].default_weight = static_cast<float>(mesh.weights[t]);
  }
  const glm::dmat3 lin(transform);
  const glm::dmat3 nrm = glm::transpose(glm::inverse(lin));
  const bool has_ict = std::all_of(mesh.primitives.begin(), mesh.primitives.end(), [](const tinygltf::Primitive& p) {
    return p.attributes.count("_ICT_VERTEX_INDEX") != 0;
  });
  bool all_normals = true, any_uv = false;
  std::vector<glm::vec3> file_normals;
  std::vector<glm::vec2> uvs;

  for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& prim = mesh.primitives[p];
    const std::string pp = prim_ptr(m, p);
    if (triangles_for(prim.mode, 3) == 0) {
      warnings.push_back("primitive " + pp + " is not triangles (mode " + std::to_string(prim.mode) + "); skipped");
      continue;
    }
    DracoDecoded* dr = draco_of[p];
    auto attribute = [&](const std::string& name) -> std::optional<FloatArray> {
      const std::string ap = pointer_join(pointer_join(pp, "attributes"), name);
      if (dr) {
        if (auto it = dr->attributes.find(name); it != dr->attributes.end()) return it->second;
      }
      auto it = prim.attributes.find(name);
      if (it == prim.attributes.end()) return std::nullopt;
      return read_floats(model, it->second, ap);
    };
    const std::string pos_ptr = pointer_join(pointer_join(pp, "attributes"), "POSITION");
    std::optional<FloatArray> pos = attribute("POSITION");
    if (!pos) fail(error_codes::invalid_gltf, "primitive has no POSITION", pointer_join(pp, "attributes"));
    if (pos->components != 3) fail(error_codes::invalid_gltf, "POSITION must be VEC3", pos_ptr);
    check_finite(pos->values, pos_ptr, "POSITION");
    const std::size_t nv = pos->count;
    const std::size_t first = f.rest_positions.size();
    if (first + nv > limits::max_face_vertices)
      fail(error_codes::too_large, "face mesh has more than " + std::to_string(limits::max_face_vertices) + " vertices",
           pos_ptr);
    // The face's per-vertex arrays (positions, normals, UVs, weld, topology scratch, the morph
    // slot map, the rig and render copies made from it): some 128 bytes a vertex.
    charge(static_cast<std::uint64_t>(nv) * 128, "the face mesh's vertices", pos_ptr);
    std::vector<std::uint32_t> idx;
    std::string idx_ptr = pointer_join(pp, "indices");
    if (dr && dr->has_indices)
      idx = dr->indices;
    else if (prim.indices >= 0)
      idx = read_indices(model, prim.indices, idx_ptr);
    else {
      idx.resize(nv);
      for (std::size_t i = 0; i < nv; ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t i = 0; i < idx.size(); ++i)
      if (idx[i] >= nv)
        fail(error_codes::index_out_of_range,
             "index " + std::to_string(idx[i]) + " at position " + std::to_string(i) + " is past the vertex count " +
                 std::to_string(nv),
             idx_ptr);
    if (prim.mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3 != 0)
      warnings.push_back(idx_ptr + ": " + std::to_string(idx.size() % 3) + " trailing indices ignored");
    if (f.triangles.size() + triangles_for(prim.mode, idx.size()) > limits::max_face_triangles)
      fail(error_codes::too_large, "face mesh has too many triangles", idx_ptr);
    charge(triangles_for(prim.mode, idx.size()) * 3 * sizeof(std::uint32_t), "the triangulated indices", idx_ptr);
    const std::vector<std::uint32_t> tris = triangulate(prim.mode, idx);
    if (f.triangles.size() + tris.size() / 3 > limits::max_face_triangles)
      fail(error_codes::too_large, "face mesh has too many triangles", idx_ptr);
    // Triangles, materials, neighbours, edges and the vertex->triangle table: some 96 bytes each.
    charge(static_cast<std::uint64_t>(tris.size() / 3) * 96, "the face mesh's triangles", idx_ptr);

    FacePrimitive fp;
    fp.name = f.name + "/" + std::to_string(p);
    if (prim.material >= 0 && static_cast<std::size_t>(prim.material) < model.materials.size())
      fp.material_name = model.materials[static_cast<std::size_t>(prim.material)].name;
    fp.material = classify_material(fp.material_name.empty() ? fp.name : fp.material_name);
    fp.first_vertex = static_cast<std::uint32_t>(first);
    fp.vertex_count = static_cast<std::uint32_t>(nv);
    fp.first_triangle = static_cast<std::uint32_t>(f.triangles.size());
    fp.triangle_count = static_cast<std::uint32_t>(tris.size() / 3);
    f.primitives.push_back(fp);
    b.gltf_primitive.push_back(p);

    for (std::size_t i = 0; i < nv; ++i) {
      const glm::dvec4 q =
          transform * glm::dvec4(pos->values[3 * i], pos->values[3 * i + 1], pos->values[3 * i + 2], 1.0);
      f.rest_positions.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z));
      check_transformed(f.rest_positions.back(), i, pos_ptr, "POSITION");
    }
    for (std::size_t i = 0; i + 2 < tris.size(); i += 3)
      f.triangles.push_back({static_cast<std::uint32_t>(first + tris[i]),
                             static_cast<std::uint32_t>(first + tris[i + 1]),
                             static_cast<std::uint32_t>(first + tris[i + 2])});
    f.triangle_materials.insert(f.triangle_materials.end(), tris.size() / 3, fp.material);

    auto same_count = [&](const FloatArray& a, const std::string& name, std::size_t comps) {
      const std::string ap = pointer_join(pointer_join(pp, "attributes"), name);
      if (a.count != nv)
        fail(error_codes::invalid_gltf,
             name + " has " + std::to_string(a.count) + " elements, POSITION " + std::to_string(nv), ap);
      if (a.components != comps) fail(error_codes::invalid_gltf, name + " has the wrong type", ap);
      check_finite(a.values, ap, name.c_str());
    };
    if (std::optional<FloatArray> n = attribute("NORMAL")) {
      same_count(*n, "NORMAL", 3);
      for (std::size_t i = 0; i < nv; ++i) {
        const glm::dvec3 q = nrm * glm::dvec3(n->values[3 * i], n->values[3 * i + 1], n->values[3 * i + 2]);
        const double len = glm::length(q);
        file_normals.push_back(len > 0.0 && std::isfinite(len) ? glm::vec3(q / len) : glm::vec3(0.0f));
      }
    } else {
      all_normals = false;
      file_normals.resize(f.rest_positions.size(), glm::vec3(0.0f));
    }
    if (std::optional<FloatArray> uv = attribute("TEXCOORD_0")) {
      same_count(*uv, "TEXCOORD_0", 2);
      any_uv = true;
      uvs.resize(first, glm::vec2(0.0f));
      for (std::size_t i = 0; i < nv; ++i) uvs.emplace_back(uv->values[2 * i], uv->values[2 * i + 1]);
    }
    uvs.resize(f.rest_positions.size(), glm::vec2(0.0f));
    if (has_ict) {
      std::optional<FloatArray> oi = attribute("_ICT_VERTEX_INDEX");
      same_count(*oi, "_ICT_VERTEX_INDEX", 1);
      for (float v : oi->values) b.original_index.push_back(v >= 0.0f && v < 1e9f ? static_cast<std::int64_t>(v) : -1);
    }

    // Morph targets: kept sparse (only vertices with a non-zero delta), in face space.
    std::vector<std::uint32_t> slot_of(nv, no_neighbour);
    for (std::size_t t = 0; t < prim.targets.size() && t < ntargets; ++t) {
      const std::string tp = pointer_join(pointer_join(pp, "targets"), t);
      MorphTarget& target = f.morph_targets[t];
      const std::array<std::pair<const char*, std::vector<glm::vec3>*>, 3> kinds{{{"POSITION", &target.position_deltas},
                                                                                  {"NORMAL", &target.normal_deltas},
                                                                                  {"TANGENT", &target.tangent_deltas}}};
      // Union of the vertices touched by POSITION/NORMAL/TANGENT: slot_of maps a primitive vertex to
      // its entry (reset after each target, so the scratch is allocated once per primitive).
      std::vector<std::uint32_t> local;              // primitive-local vertex per entry
      std::array<std::vector<glm::vec3>, 3> deltas;  // per kind, per entry
      std::array<bool, 3> present{false, false, false};
      for (std::size_t k = 0; k < kinds.size(); ++k) {
        auto it = prim.targets[t].find(kinds[k].first);
        if (it == prim.targets[t].end()) continue;
        present[k] = true;
        const std::string ap = pointer_join(tp, kinds[k].first);
        // The count first: an accessor of the wrong size is refused before it is read.
        if (it->second < 0 || static_cast<std::size_t>(it->second) >= model.accessors.size())
          fail(error_codes::index_out_of_range, "accessor " + std::to_string(it->second) + " does not exist", ap);
        if (model.accessors[static_cast<std::size_t>(it->second)].count != nv)
          fail(error_codes::invalid_gltf, "morph target has a different element count than POSITION", ap);
        std::vector<std::uint32_t> which;
        FloatArray vals;
        read_sparse_or_dense(model, it->second, ap, which, vals);
        if (vals.components < 3)
          fail(error_codes::invalid_gltf, "morph target deltas must be VEC3 (or VEC4 tangents)", ap);
        const glm::dmat3& mtx = k == 1 ? nrm : lin;
        for (std::size_t e = 0; e < which.size(); ++e) {
          const float* d = &vals.values[e * vals.components];
          if (!std::isfinite(d[0]) || !std::isfinite(d[1]) || !std::isfinite(d[2]))
            fail(error_codes::non_finite, "morph delta " + std::to_string(which[e]) + " is not finite", ap);
          if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) continue;
          std::uint32_t& slot = slot_of[which[e]];
          if (slot == no_neighbour) {
            slot = static_cast<std::uint32_t>(local.size());
            local.push_back(which[e]);
            for (auto& dk : deltas) dk.emplace_back(0.0f);
          }
          deltas[k][slot] = glm::vec3(mtx * glm::dvec3(d[0], d[1], d[2]));
          check_transformed(deltas[k][slot], which[e], ap, "morph delta");
        }
      }
      // A kind this primitive has but an earlier one lacked: zeros for the earlier entries.
      for (std::size_t k = 0; k < kinds.size(); ++k)
        if (present[k]) kinds[k].second->resize(target.vertices.size(), glm::vec3(0.0f));
      std::vector<std::uint32_t> order(local.size());
      std::iota(order.begin(), order.end(), 0u);
      if (!std::is_sorted(local.begin(), local.end()))
        std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return local[x] < local[y]; });
      for (std::uint32_t e : order) {
        target.vertices.push_back(static_cast<std::uint32_t>(first + local[e]));
        for (std::size_t k = 0; k < kinds.size(); ++k)
          if (present[k]) kinds[k].second->push_back(deltas[k][e]);
        slot_of[local[e]] = no_neighbour;
      }
      // Kinds absent from this primitive but present in an earlier one keep alignment with zeros.
      for (std::size_t k = 0; k < kinds.size(); ++k)
        if (!kinds[k].second->empty()) kinds[k].second->resize(target.vertices.size(), glm::vec3(0.0f));
    }
  }
  if (f.triangles.empty())
    fail(error_codes::no_mesh, "mesh " + f.name + " has no triangles", pointer_join("/meshes", m));
  if (any_uv) f.uvs = std::move(uvs);
  f.rest_normals = std::move(file_normals);
  if (!all_normals) {
    // Some primitives had no normals: fill those from the geometry after topology (see load_face).
    f.rest_normals.resize(f.rest_positions.size(), glm::vec3(0.0f));
  }
  if (!has_ict) b.original_index.clear();
  return b;
}

// Face space is metres with +Y up: scale and rotate positions, deltas and normals in place.
namespace anatomy {
constexpr double eye_distance_m = 0.062;  // adult interpupillary distance, mean of both sexes
constexpr double head_height_m = 0.23;    // chin to crown, adult
}  // namespace anatomy

// Distance between the centroids of the eye-material vertices either side of the midline (x = 0
// or the eyes' own middle), in file units; none when the face has no eyes on both sides.
std::optional<double> eye_distance(const FaceMesh& f) {
  glm::dvec3 sum[2] = {glm::dvec3(0.0), glm::dvec3(0.0)};
  std::size_t count[2] = {0, 0};
  double mid = 0.0;
  std::size_t all = 0;
  std::vector<char> eye(f.rest_positions.size(), 0);
  for (std::size_t t = 0; t < f.triangles.size() && t < f.triangle_materials.size(); ++t)
    if (f.triangle_materials[t] == MaterialClass::eye)
      for (std::uint32_t v : f.triangles[t])
        if (v < eye.size()) eye[v] = 1;
  for (std::size_t v = 0; v < eye.size(); ++v)
    if (eye[v]) mid += f.rest_positions[v].x, ++all;
  if (all == 0) return std::nullopt;
  mid /= static_cast<double>(all);
  for (std::size_t v = 0; v < eye.size(); ++v)
    if (eye[v]) {
      const int side = f.rest_positions[v].x >= mid ? 0 : 1;
      sum[side] += glm::dvec3(f.rest_positions[v]);
      ++count[side];
    }
  if (count[0] == 0 || count[1] == 0) return std::nullopt;
  return glm::length(sum[0] / static_cast<double>(count[0]) - sum[1] / static_cast<double>(count[1]));
}

void to_face_space(FaceMesh& f, double scale, UpAxis up) {
  auto conv = [&](glm::vec3 v, double s) {
    glm::dvec3 d(v);
    d *= s;
    if (up == UpAxis::z) d = glm::dvec3(d.x, d.z, -d.y);  // Z-up faces look down -Y: that becomes +Z
    return glm::vec3(d);
  };
  for (auto& p : f.rest_positions) p = conv(p, scale);
  for (auto& n : f.rest_normals) n = conv(n, 1.0);
  for (auto& t : f.morph_targets) {
    for (auto& d : t.position_deltas) d = conv(d, scale);
    for (auto& d : t.normal_deltas) d = conv(d, 1.0);
    for (auto& d : t.tangent_deltas) d = conv(d, 1.0);
  }
}

}  // namespace

// Fills `result` as it goes, so a failure still reports the scene info gathered before it.
void load_impl(Document doc, const LoadOptions& options, LoadResult& result) {
  tinygltf::Model model;
  parse_with_tinygltf(doc, model);
  {
    // tinygltf's own copies of every buffer and image (it has made them: their bytes exist).
    std::uint64_t copies = 0;
    for (const tinygltf::Buffer& b : model.buffers) copies += b.data.size();
    for (const tinygltf::Image& im : model.images) copies += im.image.size();
    charge(copies, "tinygltf's copies of the buffers and images", "");
  }
  SceneInfo& scene = result.scene;
  scene.generator = model.asset.generator;
  scene.extensions_used = model.extensionsUsed;
  scene.extensions_required = model.extensionsRequired;

  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    MeshInfo info;
    info.name = model.meshes[m].name;
    info.morph_target_names = target_names_of(doc.json, model, m);
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const tinygltf::Primitive& prim = model.meshes[m].primitives[p];
      PrimitiveInfo pi;
      pi.mesh = static_cast<std::uint32_t>(m);
      pi.primitive = static_cast<std::uint32_t>(p);
      pi.mode = prim.mode;
      if (prim.material >= 0 && static_cast<std::size_t>(prim.material) < model.materials.size())
        pi.material_name = model.materials[static_cast<std::size_t>(prim.material)].name;
      pi.material = classify_material(pi.material_name.empty() ? info.name : pi.material_name);
      pi.morph_target_count = static_cast<std::uint32_t>(prim.targets.size());
      auto dr = std::find_if(doc.draco.begin(), doc.draco.end(),
                             [&](const DracoPrimitive& d) { return d.mesh == m && d.primitive == p; });
      pi.draco = dr != doc.draco.end();
      const int indices = pi.draco ? dr->indices : prim.indices;
      if (auto it = prim.attributes.find("POSITION"); it != prim.attributes.end())
        pi.vertex_count = model.accessors[static_cast<std::size_t>(it->second)].count;
      const std::uint64_t nidx =
          indices >= 0 ? model.accessors[static_cast<std::size_t>(indices)].count : pi.vertex_count;
      pi.triangle_count = triangles_for(prim.mode, nidx);
      info.vertex_count += pi.vertex_count;
      info.triangle_count += pi.triangle_count;
      info.primitives.push_back(pi);
    }
    scene.meshes.push_back(std::move(info));
  }
  if (model.meshes.empty()) fail(error_codes::no_mesh, "the file has no meshes", "/meshes");

  // The face: by name, else the mesh with the most morph targets (then the most vertices).
  std::size_t chosen = 0;
  if (!options.mesh_name.empty()) {
    auto it = std::find_if(model.meshes.begin(), model.meshes.end(),
                           [&](const tinygltf::Mesh& m) { return m.name == options.mesh_name; });
    if (it == model.meshes.end())
      fail(error_codes::mesh_not_found, "no mesh named \"" + options.mesh_name + "\"", "/meshes");
    chosen = static_cast<std::size_t>(it - model.meshes.begin());
  } else {
    for (std::size_t m = 1; m < scene.meshes.size(); ++m) {
      const auto& a = scene.meshes[m];
      const auto& c = scene.meshes[chosen];
      if (a.morph_target_names.size() > c.morph_target_names.size() ||
          (a.morph_target_names.size() == c.morph_target_names.size() && a.vertex_count > c.vertex_count))
        chosen = m;
    }
  }
  scene.face_mesh = static_cast<std::int64_t>(chosen);

  std::vector<DracoDecoded> decoded;
  decoded.reserve(doc.draco.size());
  std::vector<DracoDecoded*> draco_of(model.meshes[chosen].primitives.size(), nullptr);
  for (const DracoPrimitive& d : doc.draco) {
    if (d.mesh != chosen) continue;
    decoded.push_back(decode_draco(model, d));
    draco_of[d.primitive] = &decoded.back();
  }
  const std::optional<Placement> placed = mesh_transform(model, static_cast<int>(chosen));
  if (!placed)
    result.warnings.push_back("mesh " + model.meshes[chosen].name + " is not in any node; used without a transform");
  Built built = build_face(doc, model, chosen, draco_of, placed.value_or(Placement{}), result.warnings);
  FaceMesh& face = *built.face;

  // Up axis: the caller's, else evidence from jawOpen (the jaw drops along -up), else glTF's +Y.
  scene.up = UpAxis::y;
  if (options.up) {
    scene.up = *options.up;
  } else if (auto jaw = find_target(built.names, "jawOpen", Side::none)) {
    glm::dvec3 sum(0.0);
    for (const glm::vec3& d : face.morph_targets[*jaw].position_deltas) sum += glm::dvec3(d);
    if (std::abs(sum.z) > 2.0 * std::abs(sum.y) && sum.z < 0.0) scene.up = UpAxis::z;
    scene.up_detected = glm::length(sum) > 0.0;
  }
  // Units: the caller's, else the head's height: 20-35 cm is a head (with some neck allowed).
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : face.rest_positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double height = scene.up == UpAxis::z ? hi.z - lo.z : hi.y - lo.y;
  scene.units = Units::metres;
  if (options.units) {
    scene.units = *options.units;
  } else if (height >= 0.15 && height <= 0.6) {
    scene.units_detected = true;
  } else if (height >= 15.0 && height <= 60.0) {
    scene.units = Units::centimetres;
    scene.units_detected = true;
  } else if (height >= 150.0 && height <= 600.0) {
    scene.units = Units::millimetres;
    scene.units_detected = true;
  }
  double scale = scene.units == Units::centimetres ? 0.01 : scene.units == Units::millimetres ? 0.001 : 1.0;
  scene.scale_rule = options.units ? "caller" : "unit";
  if (!options.units && !scene.units_detected && height > 0.0 && std::isfinite(height)) {
    // No unit fits: scale from anatomy. The eyes (two eye-material clusters, one each side of the
    // midline) are ~62 mm apart in adults; without them a head is ~0.23 m from chin to crown.
    const double by_height = anatomy::head_height_m / height;
    const std::optional<double> eye_gap = eye_distance(face);
    const double by_eyes = eye_gap && *eye_gap > 0.0 ? anatomy::eye_distance_m / *eye_gap : 0.0;
    const bool eyes_agree = by_eyes > 0.0 && by_eyes / by_height > 0.5 && by_eyes / by_height < 2.0;
    scale = eyes_agree ? by_eyes : by_height;
    scene.scale_rule = eyes_agree ? "eye distance" : "head height";
    std::string found = "the face is " + std::to_string(height) + " units tall";
    if (eye_gap) found += ", its eyes " + std::to_string(*eye_gap) + " units apart";
    result.warnings.push_back(found + ": not a head in m, cm or mm, so scaled by " + std::to_string(scale) +
                              " to metres by its " + scene.scale_rule +
                              (eyes_agree || !eye_gap ? "" : " (the eye distance disagreed)") +
                              "; pass units to override");
  }
  scene.scale = scale;
  if (scale != 1.0 || scene.up != UpAxis::y) to_face_space(face, scale, scene.up);
  if (scale > 1.0) {
    // Enlarging (the anatomy rule) can overflow what was finite in file units.
    const auto finite = [](const glm::vec3& v) {
      return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    bool ok = std::all_of(face.rest_positions.begin(), face.rest_positions.end(), finite);
    for (const MorphTarget& t : face.morph_targets)
      ok = ok && std::all_of(t.position_deltas.begin(), t.position_deltas.end(), finite);
    if (!ok)
      fail(error_codes::non_finite,
           "scaling the face by " + std::to_string(scale) + " to metres (" + scene.scale_rule +
               ") made a position or morph delta not finite; pass units to override",
           "/meshes/" + std::to_string(chosen));
  }

  // Which primitive is skin: named so, else the one with the most triangles (a single-material scan).
  if (std::none_of(face.primitives.begin(), face.primitives.end(),
                   [](const FacePrimitive& p) { return p.material == MaterialClass::skin; })) {
    auto biggest = std::max_element(
        face.primitives.begin(), face.primitives.end(),
        [](const FacePrimitive& a, const FacePrimitive& b) { return a.triangle_count < b.triangle_count; });
    biggest->material = MaterialClass::skin;
    std::fill_n(face.triangle_materials.begin() + biggest->first_triangle, biggest->triangle_count,
                MaterialClass::skin);
  }
  for (std::size_t i = 0; i < face.primitives.size(); ++i)
    scene.meshes[chosen].primitives[built.gltf_primitive[i]].material = face.primitives[i].material;
  build_topology(face, built.original_index);
  {
    // Normals the file lacked (or zero-length ones) from the geometry, on welded vertices.
    std::vector<glm::vec3> computed;
    compute_normals(face, face.rest_positions, computed);
    for (std::size_t v = 0; v < face.rest_normals.size(); ++v)
      if (glm::length(face.rest_normals[v]) < 0.5f) face.rest_normals[v] = computed[v];
  }
  face.bounds_min = glm::vec3(std::numeric_limits<float>::max());
  face.bounds_max = glm::vec3(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : face.rest_positions) {
    face.bounds_min = glm::min(face.bounds_min, p);
    face.bounds_max = glm::max(face.bounds_max, p);
  }

  RegionInputs rin;
  rin.asset_path = doc.from_memory ? std::filesystem::path() : doc.path;
  const json& jm = doc.json["meshes"][chosen];
  rin.mesh_extras = jm.contains("extras") ? &jm["extras"] : nullptr;
  rin.original_index = built.original_index;
  rin.use_sidecar = options.use_sidecar && !doc.from_memory;  // no folder to hold a sidecar
  rin.use_landmarks = options.use_landmarks;
  build_regions(face, rin, result.warnings);

  const RigInfo rig = recognise_rig(built.names);
  scene.rig_convention = rig.convention;
  scene.expressible_aus = rig.aus;
  result.warnings.insert(result.warnings.begin(), doc.warnings.begin(), doc.warnings.end());
  result.face = std::move(built.face);
}

}  // namespace detail

namespace {

// Runs one load under its own memory budget and turns every failure into LoadResult::error.
template <class ReadDocument>
LoadResult guarded_load(const LoadOptions& options, const std::string& name, ReadDocument&& read) {
  LoadResult result;
  result.scene.file = name;
  detail::LoadBudget budget;
  try {
    const detail::BudgetScope scope(budget);
    detail::load_impl(read(), options, result);
  } catch (const detail::LoadFailure& f) {
    result.face.reset();
    result.error = f.error;
  } catch (const std::bad_alloc&) {
    result.face.reset();
    result.error = LoadError{error_codes::too_large, "out of memory while loading", ""};
  } catch (const std::exception& e) {
    // nlohmann type errors on JSON we did not anticipate, std::out_of_range from .at(): still a
    // clear refusal, never a crash.
    result.face.reset();
    result.error = LoadError{error_codes::invalid_gltf, std::string("malformed glTF: ") + e.what(), ""};
  }
  result.memory_bytes = budget.used;
  return result;
}

}  // namespace

LoadResult load_face(const std::filesystem::path& file, const LoadOptions& options) {
  return guarded_load(options, file.string(), [&] { return detail::read_document(file, options); });
}

LoadResult load_face_from_memory(std::span<const std::uint8_t> bytes, const LoadOptions& options) {
  return guarded_load(options, "<memory>", [&] {
    if (bytes.size() > limits::max_file_bytes)
      detail::fail(error_codes::too_large,
                   std::to_string(bytes.size()) + " bytes, over the cap of " + std::to_string(limits::max_file_bytes),
                   "");
    return detail::read_document_from_memory(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), options);
  });
}

}  // namespace xf
