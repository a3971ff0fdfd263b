// xf_draco_pack IN.glb OUT.glb [--qp BITS] [--qn BITS] [--qt BITS]
//
// Draco-compresses every triangle primitive of a GLB (KHR_draco_mesh_compression) with Draco's
// *sequential* encoder, which keeps the vertex order. That matters for morph targets: glTF keeps
// them uncompressed, indexed by vertex, so they only still line up if decoding gives the vertices
// back in their original order (the extension allows exactly this). Debian's draco_transcoder
// refuses meshes with morph targets, which is why the project builds this small tool.
//
// POSITION, NORMAL and TEXCOORD_0 (float) and the indices are compressed; other attributes and all
// morph targets stay as they were. Input: a GLB with one buffer (the BIN chunk) and no EXT_meshopt.
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

struct Glb {
  json gltf;
  std::vector<std::uint8_t> bin;
};

std::uint32_t u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

Glb read_glb(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < 20 || u32(b.data()) != 0x46546C67u || u32(b.data() + 4) != 2)
    throw std::runtime_error("not a GLB 2.0 file");
  const std::size_t jlen = u32(b.data() + 12);
  if (u32(b.data() + 16) != 0x4E4F534Au || 20 + jlen > b.size()) throw std::runtime_error("bad JSON chunk");
  Glb g;
  g.gltf = json::parse(b.begin() + 20, b.begin() + static_cast<std::ptrdiff_t>(20 + jlen));
  const std::size_t at = 20 + jlen;
  if (at + 8 <= b.size() && u32(b.data() + at + 4) == 0x004E4942u) {
    const std::size_t blen = u32(b.data() + at);
    if (at + 8 + blen > b.size()) throw std::runtime_error("bad BIN chunk");
    g.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(at + 8),
                 b.begin() + static_cast<std::ptrdiff_t>(at + 8 + blen));
  }
  return g;
}

void write_glb(const std::string& path, const json& gltf, const std::vector<std::uint8_t>& bin) {
  std::string text = gltf.dump();
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> body = bin;
  while (body.size() % 4) body.push_back(0);
  const std::uint32_t total = static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + body.size());
  std::ofstream out(path, std::ios::binary);
  auto put = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  put(0x46546C67u);
  put(2);
  put(total);
  put(static_cast<std::uint32_t>(text.size()));
  put(0x4E4F534Au);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  put(static_cast<std::uint32_t>(body.size()));
  put(0x004E4942u);
  out.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

// Dense float / index reads for the accessors this tool compresses (no sparse, no normalization).
const std::uint8_t* view_data(const Glb& g, const json& acc, std::size_t elem, std::size_t& stride) {
  const json& view = g.gltf["bufferViews"][acc.at("bufferView").get<std::size_t>()];
  stride = view.value("byteStride", elem);
  const std::size_t off = view.value("byteOffset", std::size_t{0}) + acc.value("byteOffset", std::size_t{0});
  const std::size_t count = acc.at("count").get<std::size_t>();
  if (off + stride * (count - 1) + elem > g.bin.size()) throw std::runtime_error("accessor outside the BIN chunk");
  return g.bin.data() + off;
}

std::vector<float> floats(const Glb& g, const json& acc, int comps) {
  if (acc.at("componentType") != 5126 || acc.contains("sparse"))
    throw std::runtime_error("only dense float attributes are compressed");
  std::size_t stride = 0;
  const std::uint8_t* p = view_data(g, acc, sizeof(float) * static_cast<std::size_t>(comps), stride);
  const std::size_t n = acc.at("count").get<std::size_t>();
  std::vector<float> out(n * static_cast<std::size_t>(comps));
  for (std::size_t i = 0; i < n; ++i)
    std::memcpy(&out[i * static_cast<std::size_t>(comps)], p + i * stride,
                sizeof(float) * static_cast<std::size_t>(comps));
  return out;
}

std::vector<std::uint32_t> indices(const Glb& g, const json& acc) {
  const int ct = acc.at("componentType").get<int>();
  const std::size_t size = ct == 5121 ? 1 : ct == 5123 ? 2 : 4;
  std::size_t stride = 0;
  const std::uint8_t* p = view_data(g, acc, size, stride);
  const std::size_t n = acc.at("count").get<std::size_t>();
  std::vector<std::uint32_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t v = 0;
    std::memcpy(&v, p + i * stride, size);
    out[i] = v;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: xf_draco_pack IN.glb OUT.glb [--qp 16] [--qn 12] [--qt 14]\n");
    return 2;
  }
  int qp = 16, qn = 12, qt = 14;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const int v = std::atoi(argv[i + 1]);
    if (k == "--qp")
      qp = v;
    else if (k == "--qn")
      qn = v;
    else if (k == "--qt")
      qt = v;
  }
  try {
    Glb g = read_glb(argv[1]);
    json& gltf = g.gltf;
    if (gltf.value("buffers", json::array()).size() != 1)
      throw std::runtime_error("expects exactly one buffer (the BIN chunk)");
    std::vector<std::vector<std::uint8_t>> drc;  // one per compressed primitive
    std::set<std::size_t> compressed_accessors;
    for (json& mesh : gltf["meshes"]) {
      for (json& prim : mesh["primitives"]) {
        if (prim.value("mode", 4) != 4 || !prim.contains("indices")) continue;
        json& attrs = prim["attributes"];
        const json& pos_acc = gltf["accessors"][attrs.at("POSITION").get<std::size_t>()];
        const std::size_t nv = pos_acc.at("count").get<std::size_t>();
        draco::Mesh dm;
        dm.set_num_points(static_cast<std::uint32_t>(nv));
        const std::vector<std::uint32_t> idx = indices(g, gltf["accessors"][prim["indices"].get<std::size_t>()]);
        dm.SetNumFaces(idx.size() / 3);
        for (std::size_t f = 0; f < idx.size() / 3; ++f)
          dm.SetFace(
              draco::FaceIndex(static_cast<std::uint32_t>(f)),
              {draco::PointIndex(idx[3 * f]), draco::PointIndex(idx[3 * f + 1]), draco::PointIndex(idx[3 * f + 2])});
        json ext_attrs = json::object();
        const std::map<std::string, std::pair<draco::GeometryAttribute::Type, int>> kinds{
            {"POSITION", {draco::GeometryAttribute::POSITION, 3}},
            {"NORMAL", {draco::GeometryAttribute::NORMAL, 3}},
            {"TEXCOORD_0", {draco::GeometryAttribute::TEX_COORD, 2}}};
        for (const auto& [name, kind] : kinds) {
          if (!attrs.contains(name)) continue;
          const std::size_t ai = attrs[name].get<std::size_t>();
          const std::vector<float> v = floats(g, gltf["accessors"][ai], kind.second);
          draco::GeometryAttribute ga;
          ga.Init(kind.first, nullptr, static_cast<std::uint8_t>(kind.second), draco::DT_FLOAT32, false,
                  static_cast<std::int64_t>(sizeof(float)) * kind.second, 0);
          const int id = dm.AddAttribute(ga, /*identity_mapping=*/true, static_cast<std::uint32_t>(nv));
          draco::PointAttribute* pa = dm.attribute(id);
          for (std::size_t i = 0; i < nv; ++i)
            pa->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)),
                                  &v[i * static_cast<std::size_t>(kind.second)]);
          ext_attrs[name] = pa->unique_id();
          compressed_accessors.insert(ai);
        }
        draco::Encoder enc;
        enc.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
        enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, qp);
        enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, qn);
        enc.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, qt);
        draco::EncoderBuffer out;
        const draco::Status st = enc.EncodeMeshToBuffer(dm, &out);
        if (!st.ok()) throw std::runtime_error("Draco encoding failed: " + st.error_msg_string());
        compressed_accessors.insert(prim["indices"].get<std::size_t>());
        prim["extensions"]["KHR_draco_mesh_compression"] = {{"bufferView", -1 - static_cast<int>(drc.size())},
                                                            {"attributes", ext_attrs}};
        drc.emplace_back(out.data(), out.data() + out.size());
      }
    }
    // Compressed accessors lose their bufferView; the BIN chunk is rebuilt from what is still used.
    for (std::size_t ai : compressed_accessors) {
      gltf["accessors"][ai].erase("bufferView");
      gltf["accessors"][ai].erase("byteOffset");
    }
    std::set<std::size_t> used;
    for (const json& acc : gltf["accessors"]) {
      if (acc.contains("bufferView")) used.insert(acc["bufferView"].get<std::size_t>());
      if (acc.contains("sparse")) {
        used.insert(acc["sparse"]["indices"]["bufferView"].get<std::size_t>());
        used.insert(acc["sparse"]["values"]["bufferView"].get<std::size_t>());
      }
    }
    for (const json& im : gltf.value("images", json::array()))
      if (im.contains("bufferView")) used.insert(im["bufferView"].get<std::size_t>());
    std::vector<std::uint8_t> bin;
    json views = json::array();
    std::map<std::size_t, std::size_t> remap;
    auto append = [&](const std::uint8_t* data, std::size_t len, json view) {
      while (bin.size() % 4) bin.push_back(0);
      view["buffer"] = 0;
      view["byteOffset"] = bin.size();
      view["byteLength"] = len;
      bin.insert(bin.end(), data, data + len);
      views.push_back(view);
      return views.size() - 1;
    };
    for (std::size_t vi : used) {
      json v = gltf["bufferViews"][vi];
      const std::size_t off = v.value("byteOffset", std::size_t{0}), len = v.at("byteLength").get<std::size_t>();
      if (off + len > g.bin.size()) throw std::runtime_error("bufferView outside the BIN chunk");
      remap[vi] = append(g.bin.data() + off, len, v);
    }
    std::vector<std::size_t> drc_views;
    drc_views.reserve(drc.size());
    for (const auto& d : drc) drc_views.push_back(append(d.data(), d.size(), json::object()));
    for (json& acc : gltf["accessors"]) {
      if (acc.contains("bufferView")) acc["bufferView"] = remap.at(acc["bufferView"].get<std::size_t>());
      if (acc.contains("sparse")) {
        acc["sparse"]["indices"]["bufferView"] = remap.at(acc["sparse"]["indices"]["bufferView"].get<std::size_t>());
        acc["sparse"]["values"]["bufferView"] = remap.at(acc["sparse"]["values"]["bufferView"].get<std::size_t>());
      }
    }
    if (gltf.contains("images"))
      for (json& im : gltf["images"])
        if (im.contains("bufferView")) im["bufferView"] = remap.at(im["bufferView"].get<std::size_t>());
    for (json& mesh : gltf["meshes"])
      for (json& prim : mesh["primitives"])
        if (prim.contains("extensions") && prim["extensions"].contains("KHR_draco_mesh_compression")) {
          json& d = prim["extensions"]["KHR_draco_mesh_compression"];
          d["bufferView"] = drc_views.at(static_cast<std::size_t>(-1 - d["bufferView"].get<int>()));
        }
    gltf["bufferViews"] = views;
    gltf["buffers"] = json::array({{{"byteLength", bin.size()}}});
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
      json& list = gltf[key];
      if (!list.is_array()) list = json::array();
      if (std::find(list.begin(), list.end(), "KHR_draco_mesh_compression") == list.end())
        list.push_back("KHR_draco_mesh_compression");
    }
    gltf["asset"]["extras"]["xf_draco_pack"] = {
        {"encoding", "sequential"}, {"position_bits", qp}, {"normal_bits", qn}, {"texcoord_bits", qt}};
    write_glb(argv[2], gltf, bin);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xf_draco_pack: %s\n", e.what());
    return 1;
  }
  return 0;
}
