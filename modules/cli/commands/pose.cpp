// `xf pose`: an expression on a face asset, without a world.
//   xf pose FILE --expression fear [--intensity 0.8] [--family seed|emfacs] [--au 12R:0.8 ...]
//                [--time 0.3] [--out posed.glb|posed.obj] [--rig override.json] [--presets mine.json]
// Prints JSON: the AU intensities T seconds after the expression starts (the same envelopes the
// expression system runs; no autonomic blink), the morph weights they produce, the AUs this rig
// cannot express, and per face region the largest vertex displacement in millimetres. With --out,
// writes the posed mesh (positions and recomputed normals; no morph targets) as GLB or OBJ.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <components/au_pose.hpp>
#include <components/emotion.hpp>
#include <components/face.hpp>
#include <xf/assets/loader.hpp>
#include <xf/facs/expression.hpp>

#include "command.hpp"

namespace {

using json = nlohmann::ordered_json;  // keys in the order written
using xf::cli::Args;

// Rounded for reading (floats printed in full look like 0.800000011920929).
double round6(double x) { return std::isfinite(x) ? std::round(x * 1e6) / 1e6 : 0.0; }

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Triangle ranges to write: the asset's primitives, or everything as one when it lists none.
std::vector<xf::FacePrimitive> primitives_of(const xf::FaceMesh& mesh) {
  if (!mesh.primitives.empty()) return mesh.primitives;
  xf::FacePrimitive all;
  all.name = mesh.name;
  all.triangle_count = static_cast<std::uint32_t>(mesh.triangles.size());
  return {all};
}

void write_obj(const std::filesystem::path& file, const xf::FaceMesh& mesh, const xf::Face& face) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write '" + file.string() + "'");
  out << "# posed by xf pose (ExtremeFace); metres, +Y up\n";
  char line[128];
  for (const glm::vec3& p : face.positions) {
    std::snprintf(line, sizeof line, "v %.7g %.7g %.7g\n", static_cast<double>(p.x), static_cast<double>(p.y),
                  static_cast<double>(p.z));
    out << line;
  }
  for (const glm::vec3& n : face.normals) {
    std::snprintf(line, sizeof line, "vn %.6g %.6g %.6g\n", static_cast<double>(n.x), static_cast<double>(n.y),
                  static_cast<double>(n.z));
    out << line;
  }
  for (const xf::FacePrimitive& prim : primitives_of(mesh)) {
    out << "g " << (prim.name.empty() ? "primitive" : prim.name) << "\n";
    for (std::uint32_t t = prim.first_triangle;
         t < prim.first_triangle + prim.triangle_count && t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      out << "f " << tri[0] + 1 << "//" << tri[0] + 1 << " " << tri[1] + 1 << "//" << tri[1] + 1 << " " << tri[2] + 1
          << "//" << tri[2] + 1 << "\n";
    }
  }
  if (!out) throw std::runtime_error("error writing '" + file.string() + "'");
}

// A minimal glTF 2.0 binary: one buffer (positions, normals, then each primitive's indices), one
// mesh with a primitive per asset primitive sharing the vertex accessors, one node.
void write_glb(const std::filesystem::path& file, const xf::FaceMesh& mesh, const xf::Face& face) {
  std::vector<unsigned char> bin;
  auto append = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    bin.insert(bin.end(), b, b + n);
    while (bin.size() % 4 != 0) bin.push_back(0);
  };
  const std::size_t nv = face.positions.size();
  json views = json::array(), accessors = json::array(), prims = json::array(), materials = json::array();
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : face.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const std::size_t pos_offset = bin.size();
  append(face.positions.data(), nv * sizeof(glm::vec3));
  views.push_back(
      {{"buffer", 0}, {"byteOffset", pos_offset}, {"byteLength", nv * sizeof(glm::vec3)}, {"target", 34962}});
  accessors.push_back({{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", nv},
                       {"type", "VEC3"},
                       {"min", {lo.x, lo.y, lo.z}},
                       {"max", {hi.x, hi.y, hi.z}}});
  const std::size_t nrm_offset = bin.size();
  append(face.normals.data(), nv * sizeof(glm::vec3));
  views.push_back(
      {{"buffer", 0}, {"byteOffset", nrm_offset}, {"byteLength", nv * sizeof(glm::vec3)}, {"target", 34962}});
  accessors.push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}});
  for (const xf::FacePrimitive& prim : primitives_of(mesh)) {
    std::vector<std::uint32_t> idx;
    for (std::uint32_t t = prim.first_triangle;
         t < prim.first_triangle + prim.triangle_count && t < mesh.triangles.size(); ++t)
      idx.insert(idx.end(), mesh.triangles[t].begin(), mesh.triangles[t].end());
    if (idx.empty()) continue;
    const std::size_t off = bin.size();
    append(idx.data(), idx.size() * sizeof(std::uint32_t));
    views.push_back(
        {{"buffer", 0}, {"byteOffset", off}, {"byteLength", idx.size() * sizeof(std::uint32_t)}, {"target", 34963}});
    accessors.push_back(
        {{"bufferView", views.size() - 1}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}});
    materials.push_back({{"name", prim.material_name.empty() ? prim.name : prim.material_name}});
    prims.push_back({{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
                     {"indices", accessors.size() - 1},
                     {"material", materials.size() - 1},
                     {"mode", 4}});
  }
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "xf pose (ExtremeFace)"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", {0}}}}},
              {"nodes", {{{"name", mesh.name}, {"mesh", 0}}}},
              {"meshes", {{{"name", mesh.name}, {"primitives", prims}}}},
              {"materials", materials},
              {"buffers", {{{"byteLength", bin.size()}}}},
              {"bufferViews", views},
              {"accessors", accessors}};
  std::string text = doc.dump();
  while (text.size() % 4 != 0) text.push_back(' ');
  const auto u32 = [](std::size_t x) { return static_cast<std::uint32_t>(x); };
  const std::uint32_t total = u32(12 + 8 + text.size() + 8 + bin.size());
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write '" + file.string() + "'");
  const std::uint32_t header[3] = {0x46546C67u, 2u, total};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  const std::uint32_t json_chunk[2] = {u32(text.size()), 0x4E4F534Au};
  out.write(reinterpret_cast<const char*>(json_chunk), sizeof json_chunk);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  const std::uint32_t bin_chunk[2] = {u32(bin.size()), 0x004E4942u};
  out.write(reinterpret_cast<const char*>(bin_chunk), sizeof bin_chunk);
  out.write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
  if (!out) throw std::runtime_error("error writing '" + file.string() + "'");
}

int run_pose(const Args& args) {
  using namespace xf;
  using namespace xf::facs;
  if (args.positional().size() != 1) throw std::invalid_argument("expected one FILE (a .glb or .gltf face asset)");
  const std::string file = args.positional()[0];
  const std::string expression = args.get_or("expression", "");
  const auto aus = args.all("au");
  if (expression.empty() && aus.empty()) throw std::invalid_argument("give --expression NAME and/or --au CODE:X");
  const double intensity = args.number_or("intensity", 1.0);
  if (!(intensity >= 0.0 && intensity <= 1.0)) throw std::invalid_argument("--intensity must be in 0..1");
  const double time_s = args.number_or("time", 1.0);
  if (!(time_s >= 0.0 && time_s <= 3600.0)) throw std::invalid_argument("--time must be in 0..3600 seconds");

  FacsLibrary lib;
  try {
    if (const auto p = args.get("presets")) lib.presets.merge(load_presets_file(*p));
  } catch (const FacsError& e) {
    xf::cli::print_error("bad_presets", e.what());
    return 1;
  }
  AuPose pose;
  pose.family = args.get_or("family", "emfacs");
  pose.blink_enabled = false;  // a pose, not a performance: no autonomic blink
  if (!lib.presets.find(pose.family)) {
    std::string known;
    for (const auto& f : lib.presets.families) known += (known.empty() ? "" : ", ") + f.name;
    xf::cli::print_error("unknown_family", "no preset family '" + pose.family + "' (known: " + known + ")");
    return 2;
  }
  Emotion emotion;
  if (!expression.empty() && expression != "neutral") {
    const auto kind = emotion_from_name(expression);
    const PresetFamily& fam = *lib.presets.find(pose.family);
    if (!kind || !fam.defined[static_cast<std::size_t>(*kind)]) {
      std::string known;
      for (std::size_t k = 0; k < emotion_count; ++k)
        if (fam.defined[k])
          known += (known.empty() ? "" : ", ") + std::string(emotion_name(static_cast<EmotionKind>(k)));
      xf::cli::print_error("unknown_expression", "family '" + pose.family + "' has no expression '" + expression +
                                                     "' (it has: " + known + ")");
      return 2;
    }
    emotion[*kind] = static_cast<float>(intensity);
  }
  try {
    for (const std::string& a : aus) {
      const AuSetting s = parse_au_setting(a);
      set_au(pose, s.code.au, s.code.side, s.intensity);
    }
  } catch (const FacsError& e) {
    xf::cli::print_error("bad_au", e.what());
    return 2;
  }

  const LoadResult loaded = load_face(file);
  if (!loaded.face) {
    xf::cli::print_error(loaded.error ? loaded.error->code : "load_failed",
                         loaded.error ? loaded.error->message : "no face",
                         loaded.error ? loaded.error->json_pointer : "");
    return 1;
  }
  const FaceMesh& mesh = *loaded.face;
  try {
    if (const auto r = args.get("rig")) lib.rig_overrides[mesh.name] = load_rig_override_file(*r);
  } catch (const FacsError& e) {
    xf::cli::print_error("bad_rig_override", e.what());
    return 1;
  }

  Pcg32 rng;
  const auto t_ns = static_cast<std::int64_t>(std::llround(time_s * 1e9));
  step_pose(lib, pose, &emotion, 0, t_ns, rng);
  const FaceRig rig = FaceRig::build(mesh, lib);
  Face face = make_face(mesh, 0);
  DeformState state;
  pose_face(mesh, rig, state, pose.intensity, face, true);

  json out;
  out["file"] = file;
  out["mesh"] = mesh.name;
  out["expression"] = expression.empty() ? "neutral" : expression;
  out["family"] = pose.family;
  out["intensity"] = round6(intensity);
  out["time_s"] = round6(time_s);
  json au_list = json::array();
  json unmapped = json::array();
  const auto& cat = catalogue();
  auto contains = [](const std::vector<std::size_t>& v, std::size_t x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  for (std::size_t i = 0; i < au_count; ++i) {
    const float l = pose.intensity[au_slot(i, 0)], r = pose.intensity[au_slot(i, 1)];
    if (l == 0.0f && r == 0.0f) continue;
    const bool inexpressible = contains(rig.mapping.inexpressible_aus, i);
    au_list.push_back({{"code", au_label(i)},
                       {"name", cat[i].name},
                       {"left", round6(l)},
                       {"right", round6(r)},
                       {"letter", std::string(1, intensity_letter(std::max(l, r)))},
                       {"rig", inexpressible                              ? "none"
                               : contains(rig.mapping.approximate_aus, i) ? "approximate"
                                                                          : "mapped"}});
    if (inexpressible) unmapped.push_back({{"code", au_label(i)}, {"name", cat[i].name}});
  }
  out["aus"] = au_list;
  json weights = json::object();
  for (std::size_t t = 0; t < face.morph_weights.size(); ++t)
    if (face.morph_weights[t] != 0.0f) weights[mesh.morph_targets[t].name] = round6(face.morph_weights[t]);
  out["morph_weights"] = weights;
  out["unmapped_aus"] = unmapped;
  json all_inexpressible = json::array();
  for (std::size_t a : rig.mapping.inexpressible_aus) all_inexpressible.push_back(au_label(a));
  out["rig"] = {{"inexpressible_aus", all_inexpressible}, {"unmapped_targets", rig.mapping.unmapped_targets}};
  json approx = json::array();
  for (std::size_t a : rig.mapping.approximate_aus) approx.push_back(au_label(a));
  out["rig"]["approximate_aus"] = approx;

  double overall = 0.0;
  for (std::size_t v = 0; v < face.positions.size(); ++v)
    overall = std::max(overall, static_cast<double>(glm::length(face.positions[v] - mesh.rest_positions[v])));
  json regions = json::object();
  for (const FaceRegion& r : mesh.regions) {
    double worst = 0.0;
    std::uint32_t at = 0;
    for (std::uint32_t v : r.vertices) {
      const double d = glm::length(face.positions[v] - mesh.rest_positions[v]);
      if (d > worst) {
        worst = d;
        at = v;
      }
    }
    const glm::vec3 disp = face.positions[at] - mesh.rest_positions[at];
    regions[r.name] = {
        {"max_displacement_mm", round6(1000.0 * worst)},
        {"vertex", at},
        {"displacement_mm", {round6(1000.0 * disp.x), round6(1000.0 * disp.y), round6(1000.0 * disp.z)}}};
  }
  out["regions"] = regions;
  out["max_displacement_mm"] = round6(1000.0 * overall);

  if (const auto o = args.get("out")) {
    const std::string ext = lower_extension(*o);
    try {
      if (ext == ".obj")
        write_obj(*o, mesh, face);
      else if (ext == ".glb")
        write_glb(*o, mesh, face);
      else {
        xf::cli::print_error("bad_output", "--out must end in .glb or .obj", *o);
        return 2;
      }
    } catch (const std::exception& e) {
      xf::cli::print_error("io_error", e.what(), *o);
      return 1;
    }
    out["out"] = *o;
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

XF_COMMAND(pose,
           "FILE --expression NAME [--intensity X] [--family seed|emfacs] [--au CODE:X ...] [--time T] [--out "
           "posed.glb|posed.obj] [--rig FILE] [--presets FILE]",
           "pose a face asset with a FACS expression; prints AU intensities, morph weights, unmapped AUs and "
           "per-region displacement (mm) as JSON",
           {}, run_pose);
