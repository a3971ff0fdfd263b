// Our own validation of a glTF / GLB file, before tinygltf parses it. tinygltf 2.7 trusts much of
// what it reads (indices into arrays, Draco attribute ids, file paths relative to the working
// directory), so everything it would touch is checked here first, with the JSON pointer of the
// offending part; afterwards tinygltf reads no file itself (its callbacks serve what we read).
#include <meshoptimizer.h>
#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <set>

#include "detail.hpp"
#include "xf/assets/json_pointer.hpp"

namespace xf::detail {

void fail(std::string code, std::string message, std::string json_pointer) {
  throw LoadFailure(LoadError{std::move(code), std::move(message), std::move(json_pointer)});
}

namespace {
thread_local LoadBudget* active_budget = nullptr;
}  // namespace

BudgetScope::BudgetScope(LoadBudget& b) : previous_(active_budget) { active_budget = &b; }
BudgetScope::~BudgetScope() { active_budget = previous_; }

void charge(std::uint64_t bytes, const std::string& what, const std::string& json_pointer) {
  LoadBudget* b = active_budget;
  if (!b) return;
  if (bytes > limits::max_load_bytes - std::min(b->used, limits::max_load_bytes))
    fail(error_codes::too_large,
         what + " needs " + std::to_string(bytes) + " bytes; with the " + std::to_string(b->used) +
             " this load already holds that passes its memory cap of " + std::to_string(limits::max_load_bytes) +
             " bytes",
         json_pointer);
  b->used += bytes;
}

std::string pointer(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out = pointer_join(out, p);
  return out;
}

std::string pointer_join(const std::string& base, std::string_view part) {
  return base + "/" + json_pointer_token(part);
}

std::string pointer_join(const std::string& base, std::size_t index) { return base + "/" + std::to_string(index); }

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::uint32_t glb_magic = 0x46546C67u;   // "glTF"
constexpr std::uint32_t chunk_json = 0x4E4F534Au;  // "JSON"
constexpr std::uint32_t chunk_bin = 0x004E4942u;   // "BIN\0"
constexpr std::size_t max_json_depth = 256;

std::uint32_t read_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);  // GLB is little-endian, as is every platform we build for
  return v;
}

std::vector<std::uint8_t> read_whole_file(const fs::path& path, std::uint64_t cap, const std::string& ptr) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(error_codes::file_not_found, "no such file: " + path.string(), ptr);
  if (!fs::is_regular_file(path, ec)) fail(error_codes::io_error, "not a regular file: " + path.string(), ptr);
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(error_codes::io_error, "cannot stat " + path.string() + ": " + ec.message(), ptr);
  if (size > cap)
    fail(error_codes::too_large,
         path.filename().string() + " is " + std::to_string(size) + " bytes, over the cap of " + std::to_string(cap),
         ptr);
  charge(size, path.filename().string(), ptr);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(error_codes::io_error, "cannot open " + path.string(), ptr);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    fail(error_codes::io_error, "cannot read " + path.string(), ptr);
  return bytes;
}

// nlohmann::json parses recursively: a file of a million '[' would overflow the stack (ours and
// tinygltf's, which parses the same text), so nesting is measured first.
void check_json_depth(const char* text, std::size_t size) {
  std::size_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > max_json_depth)
        fail(error_codes::bad_json, "JSON nested deeper than " + std::to_string(max_json_depth) + " levels");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// ---- small schema helpers -------------------------------------------------------------------

const json* member(const json& o, const char* key) {
  if (!o.is_object()) return nullptr;
  auto it = o.find(key);
  return it == o.end() ? nullptr : &*it;
}

std::uint64_t as_uint(const json& v, const std::string& ptr, std::uint64_t max_value) {
  std::uint64_t out = 0;
  if (v.is_number_unsigned())
    out = v.get<std::uint64_t>();
  else if (v.is_number_integer() && v.get<std::int64_t>() >= 0)
    out = static_cast<std::uint64_t>(v.get<std::int64_t>());
  else
    fail(error_codes::invalid_gltf, "expected a non-negative integer", ptr);
  if (out > max_value)
    fail(error_codes::too_large, std::to_string(out) + " is over the limit of " + std::to_string(max_value), ptr);
  return out;
}

std::uint64_t uint_member(const json& o, const char* key, const std::string& ptr, std::uint64_t fallback,
                          std::uint64_t max_value, bool required = false) {
  const json* v = member(o, key);
  if (!v) {
    if (required) fail(error_codes::invalid_gltf, std::string("missing required \"") + key + "\"", ptr);
    return fallback;
  }
  return as_uint(*v, pointer_join(ptr, key), max_value);
}

const json& array_member(const json& root, const char* key) {
  static const json empty = json::array();
  const json* v = member(root, key);
  if (!v) return empty;
  if (!v->is_array()) fail(error_codes::invalid_gltf, std::string("\"") + key + "\" must be an array", pointer({key}));
  if (v->size() > limits::max_array_entries)
    fail(error_codes::too_large, std::string("\"") + key + "\" has " + std::to_string(v->size()) + " entries",
         pointer({key}));
  return *v;
}

std::uint64_t index_into(const json& o, const char* key, const std::string& ptr, std::size_t array_size,
                         const char* what, bool required) {
  const json* v = member(o, key);
  if (!v) {
    if (required) fail(error_codes::invalid_gltf, std::string("missing required \"") + key + "\"", ptr);
    return UINT64_MAX;
  }
  const std::string p = pointer_join(ptr, key);
  const std::uint64_t i = as_uint(*v, p, UINT64_MAX);
  if (i >= array_size)
    fail(error_codes::index_out_of_range,
         std::string(what) + " " + std::to_string(i) + " does not exist (there are " + std::to_string(array_size) + ")",
         p);
  return i;
}

std::size_t component_size(std::uint64_t component_type) {
  switch (component_type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

std::size_t component_count(const std::string& type) {
  static const std::array<std::pair<const char*, std::size_t>, 7> types{
      {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}}};
  for (auto& [n, c] : types)
    if (type == n) return c;
  return 0;
}

// Element size with the column padding the spec requires for small matrices.
std::size_t element_size(const std::string& type, std::size_t csize) {
  if (type == "MAT2" && csize == 1) return 8;
  if (type == "MAT3" && csize == 1) return 12;
  if (type == "MAT3" && csize == 2) return 24;
  return component_count(type) * csize;
}

// ---- URIs -----------------------------------------------------------------------------------

std::string percent_decode(const std::string& s) {
  // Same decoding as tinygltf's dlib::urldecode, so the path we check is the path it asks for.
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else if (s[i] == '+') {
      out += ' ';
    } else {
      out += s[i];
    }
  }
  return out;
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// Decoded size of a data: URI's payload, without decoding it.
std::uint64_t data_uri_size(const std::string& uri, const std::string& ptr) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos) fail(error_codes::bad_data_uri, "data: URI without a comma", ptr);
  const std::string header = uri.substr(0, comma);
  if (header.size() < 7 || header.compare(header.size() - 7, 7, ";base64") != 0)
    fail(error_codes::bad_data_uri, "only base64 data: URIs are supported", ptr);
  std::size_t n = uri.size() - comma - 1;
  std::size_t pad = 0;
  for (std::size_t i = uri.size(); i > comma + 1 && uri[i - 1] == '=' && pad < 2; --i) ++pad;
  return (n / 4) * 3 - std::min<std::size_t>(pad, (n / 4) * 3);
}

std::vector<std::uint8_t> decode_base64(std::string_view s, const std::string& ptr) {
  static const auto table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(a[i])] = i;
    return t;
  }();
  charge(s.size() / 4 * 3, "a decoded data: URI", ptr);
  std::vector<std::uint8_t> out;
  out.reserve(s.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    const int v = table[static_cast<unsigned char>(c)];
    if (v < 0) fail(error_codes::bad_data_uri, "invalid base64 character in data: URI", ptr);
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xffu));
    }
  }
  return out;
}

// Checks a non-data URI and returns the file it names, inside the asset folder.
fs::path resolve_relative_uri(const Document& doc, const std::string& uri, const std::string& ptr) {
  if (uri.empty()) fail(error_codes::invalid_gltf, "empty uri", ptr);
  const std::string decoded = percent_decode(uri);
  if (decoded.find('\0') != std::string::npos) fail(error_codes::invalid_gltf, "uri contains a NUL character", ptr);
  if (decoded[0] == '/' || decoded[0] == '\\' ||
      (decoded.size() >= 2 && std::isalpha(static_cast<unsigned char>(decoded[0])) && decoded[1] == ':' &&
       (decoded.size() == 2 || decoded[2] == '/' || decoded[2] == '\\')))
    fail(error_codes::absolute_path, "absolute path \"" + uri + "\": files are read only inside the asset's folder",
         ptr);
  // A scheme: letters, digits, + - . before the first ':' (RFC 3986). Only data: is allowed.
  const std::size_t colon = decoded.find(':');
  if (colon != std::string::npos) {
    const std::string scheme = decoded.substr(0, colon);
    const bool looks_like_scheme =
        !scheme.empty() && std::isalpha(static_cast<unsigned char>(scheme[0])) &&
        std::all_of(scheme.begin(), scheme.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
        });
    if (looks_like_scheme)
      fail(error_codes::uri_scheme,
           "URI scheme \"" + scheme + ":\" refused: only data: URIs and relative paths are read", ptr);
  }
  std::size_t start = 0;
  while (start <= decoded.size()) {
    std::size_t end = decoded.find_first_of("/\\", start);
    if (end == std::string::npos) end = decoded.size();
    if (decoded.compare(start, end - start, "..") == 0)
      fail(error_codes::path_escape, "\"" + uri + "\" climbs out of the asset's folder with \"..\"", ptr);
    start = end + 1;
  }
  if (doc.from_memory)
    fail(error_codes::file_not_found,
         "\"" + uri +
             "\" names an external file, but this asset was loaded from memory: there is no folder to read it from "
             "(embed it as a data: URI or in the GLB's BIN chunk)",
         ptr);
  fs::path resolved = doc.folder / fs::path(decoded);
  // Symbolic links may still lead outside: compare canonical paths.
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(resolved, ec);
  const fs::path folder = fs::weakly_canonical(doc.folder, ec);
  auto [fe, ce] = std::mismatch(folder.begin(), folder.end(), canon.begin(), canon.end());
  if (fe != folder.end()) fail(error_codes::path_escape, "\"" + uri + "\" resolves outside the asset's folder", ptr);
  (void)ce;
  return resolved;
}

// The path tinygltf will ask its callbacks for (its JoinPath(basedir, urldecode(uri))).
std::string tinygltf_path(const Document& doc, const std::string& uri) {
  std::string decoded = percent_decode(uri);
  if (doc.base_dir.empty()) return decoded;
  if (doc.base_dir.back() == '/' || doc.base_dir.back() == '\\') return doc.base_dir + decoded;
  return doc.base_dir + "/" + decoded;
}

// ---- the checks -----------------------------------------------------------------------------

struct Checked {
  std::vector<std::uint64_t> buffer_lengths;
  std::vector<std::vector<std::uint8_t>> buffer_bytes;  // filled only where meshopt needs them
  std::vector<bool> meshopt_fallback;
  std::vector<std::uint64_t> view_lengths;
};

void split_glb(Document& doc) {
  const std::size_t size = doc.bytes.size();
  if (size < 12) fail(error_codes::truncated, "GLB shorter than its 12-byte header", "");
  if (read_u32(doc.bytes.data()) != glb_magic) fail(error_codes::bad_glb, "not a GLB file (magic is not \"glTF\")", "");
  const std::uint32_t version = read_u32(doc.bytes.data() + 4);
  if (version != 2)
    fail(error_codes::unsupported_version, "GLB container version " + std::to_string(version) + ", expected 2", "");
  const std::uint64_t length = read_u32(doc.bytes.data() + 8);
  if (length > size)
    fail(error_codes::truncated,
         "GLB header says " + std::to_string(length) + " bytes, file has " + std::to_string(size), "");
  if (length < size)
    doc.warnings.push_back("GLB has " + std::to_string(size - length) + " bytes after its stated length; ignored");
  if (length < 20) fail(error_codes::truncated, "GLB has no room for its JSON chunk", "");
  const std::uint64_t json_len = read_u32(doc.bytes.data() + 12);
  const std::uint32_t json_type = read_u32(doc.bytes.data() + 16);
  if (json_type != chunk_json) fail(error_codes::bad_glb, "first GLB chunk is not JSON", "");
  if (json_len == 0) fail(error_codes::bad_glb, "GLB JSON chunk is empty", "");
  if (20 + json_len > length)
    fail(error_codes::truncated,
         "GLB JSON chunk of " + std::to_string(json_len) + " bytes runs past the end of the file", "");
  if (json_len > limits::max_json_bytes) fail(error_codes::too_large, "GLB JSON chunk over the cap", "");
  doc.json_offset = 20;
  doc.json_size = static_cast<std::size_t>(json_len);
  std::uint64_t at = 20 + json_len;
  bool first_after_json = true;
  while (at + 8 <= length) {
    const std::uint64_t len = read_u32(doc.bytes.data() + at);
    const std::uint32_t type = read_u32(doc.bytes.data() + at + 4);
    if (at + 8 + len > length)
      fail(error_codes::truncated,
           "GLB chunk at byte " + std::to_string(at) + " claims " + std::to_string(len) +
               " bytes, past the end of the file",
           "");
    if (type == chunk_json) fail(error_codes::bad_glb, "GLB has a second JSON chunk", "");
    if (type == chunk_bin) {
      if (!first_after_json) fail(error_codes::bad_glb, "GLB BIN chunk is not the second chunk", "");
      doc.bin_offset = static_cast<std::size_t>(at + 8);
      doc.bin_size = static_cast<std::size_t>(len);
    }
    // Unknown chunk types are skipped, as the GLB spec asks.
    first_after_json = false;
    at += 8 + len;
  }
  if (at != length && at < length) fail(error_codes::truncated, "GLB ends inside a chunk header", "");
}

void check_asset(const json& root) {
  const json* asset = member(root, "asset");
  if (!asset || !asset->is_object()) fail(error_codes::invalid_gltf, "missing \"asset\" object", "/asset");
  const json* version = member(*asset, "version");
  if (!version || !version->is_string()) fail(error_codes::invalid_gltf, "missing asset.version", "/asset/version");
  const std::string v = version->get<std::string>();
  if (v.rfind("2.", 0) != 0)
    fail(error_codes::unsupported_version, "glTF version " + v + ": only 2.x is read", "/asset/version");
  if (const json* mv = member(*asset, "minVersion"); mv && mv->is_string() && mv->get<std::string>() != "2.0")
    fail(error_codes::unsupported_version, "asset.minVersion " + mv->get<std::string>() + " is newer than 2.0",
         "/asset/minVersion");
}

void check_extensions(const json& root, const LoadOptions& options, Document& doc) {
  static const std::set<std::string> supported{"KHR_draco_mesh_compression", "KHR_mesh_quantization",
                                               "EXT_meshopt_compression"};
  // Extensions that only change how textures are stored: the geometry is still readable.
  static const std::set<std::string> texture_only{"KHR_texture_basisu", "EXT_texture_webp", "EXT_texture_avif",
                                                  "KHR_texture_transform"};
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    const json& list = array_member(root, key);
    for (std::size_t i = 0; i < list.size(); ++i)
      if (!list[i].is_string())
        fail(error_codes::invalid_gltf, "extension names are strings", pointer_join(pointer({key}), i));
  }
  const json& required = array_member(root, "extensionsRequired");
  for (std::size_t i = 0; i < required.size(); ++i) {
    const std::string name = required[i].get<std::string>();
    if (supported.count(name)) continue;
    const std::string ptr = pointer_join("/extensionsRequired", i);
    if (texture_only.count(name)) {
      if (!options.skip_unsupported_textures)
        fail(error_codes::unsupported_extension,
             "required extension " + name +
                 " is not supported (it only affects textures: load with "
                 "skip_unsupported_textures / --skip-unsupported-textures to read the geometry alone)",
             ptr);
      doc.warnings.push_back("required texture extension " + name +
                             " is not supported: textures skipped, geometry loaded");
      continue;
    }
    fail(error_codes::unsupported_extension, "required extension " + name + " is not supported", ptr);
  }
}

// `expected_min` bytes must be there; buffers (exact) are cut to their declared length, since
// tinygltf wants the file to be exactly that long and the spec allows trailing bytes.
void check_uri_and_read(Document& doc, const std::string& uri, const std::string& ptr, std::uint64_t cap,
                        std::uint64_t expected_min, bool exact, std::vector<std::uint8_t>* keep) {
  if (is_data_uri(uri)) {
    const std::uint64_t n = data_uri_size(uri, ptr);
    if (n > cap) fail(error_codes::too_large, "data: URI of " + std::to_string(n) + " bytes over the cap", ptr);
    if (n < expected_min)
      fail(error_codes::truncated,
           "data: URI holds " + std::to_string(n) + " bytes, " + std::to_string(expected_min) + " declared", ptr);
    if (keep) *keep = decode_base64(std::string_view(uri).substr(uri.find(',') + 1), ptr);
    return;
  }
  const fs::path file = resolve_relative_uri(doc, uri, ptr);
  std::vector<std::uint8_t> bytes = read_whole_file(file, cap, ptr);
  if (bytes.size() < expected_min)
    fail(error_codes::truncated,
         file.filename().string() + " has " + std::to_string(bytes.size()) + " bytes, " + std::to_string(expected_min) +
             " declared",
         ptr);
  if (exact && bytes.size() > expected_min) bytes.resize(static_cast<std::size_t>(expected_min));
  if (keep) *keep = bytes;
  doc.files[tinygltf_path(doc, uri)] = std::move(bytes);
}

void check_buffers(Document& doc, const json& root, Checked& c) {
  const json& buffers = array_member(root, "buffers");
  std::uint64_t total = 0;
  c.buffer_lengths.resize(buffers.size());
  c.buffer_bytes.resize(buffers.size());
  c.meshopt_fallback.assign(buffers.size(), false);
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const std::string ptr = pointer_join("/buffers", i);
    const json& b = buffers[i];
    if (!b.is_object()) fail(error_codes::invalid_gltf, "buffer is not an object", ptr);
    const std::uint64_t len = uint_member(b, "byteLength", ptr, 0, limits::max_file_bytes, true);
    if (len == 0)
      fail(error_codes::invalid_gltf, "buffer byteLength must be at least 1", pointer_join(ptr, "byteLength"));
    total += len;
    if (total > limits::max_total_buffer_bytes)
      fail(error_codes::too_large,
           "buffers add up to more than " + std::to_string(limits::max_total_buffer_bytes) + " bytes", ptr);
    c.buffer_lengths[i] = len;
    if (const json* ext = member(b, "extensions"); ext && member(*ext, "EXT_meshopt_compression")) {
      const json* fb = member(*member(*ext, "EXT_meshopt_compression"), "fallback");
      c.meshopt_fallback[i] = fb && fb->is_boolean() && fb->get<bool>();
    }
    const json* uri = member(b, "uri");
    if (uri && !uri->is_string()) fail(error_codes::invalid_gltf, "uri must be a string", pointer_join(ptr, "uri"));
    if (!uri) {
      if (c.meshopt_fallback[i]) continue;  // filled by the meshopt decoder
      if (!doc.glb || i != 0)
        fail(error_codes::invalid_gltf, "buffer has no uri (only a GLB's first buffer may use the BIN chunk)", ptr);
      if (doc.bin_size == 0) fail(error_codes::bad_glb, "buffer 0 refers to a BIN chunk the GLB does not have", ptr);
      if (doc.bin_size < len)
        fail(error_codes::truncated,
             "BIN chunk has " + std::to_string(doc.bin_size) + " bytes, buffer 0 declares " + std::to_string(len),
             pointer_join(ptr, "byteLength"));
      continue;
    }
    check_uri_and_read(doc, uri->get<std::string>(), pointer_join(ptr, "uri"), limits::max_file_bytes, len, true,
                       nullptr);
  }
}

void check_buffer_views(const json& root, Checked& c, bool& any_meshopt) {
  const json& views = array_member(root, "bufferViews");
  c.view_lengths.resize(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string ptr = pointer_join("/bufferViews", i);
    const json& v = views[i];
    if (!v.is_object()) fail(error_codes::invalid_gltf, "bufferView is not an object", ptr);
    const std::uint64_t b = index_into(v, "buffer", ptr, c.buffer_lengths.size(), "buffer", true);
    const std::uint64_t off = uint_member(v, "byteOffset", ptr, 0, limits::max_file_bytes);
    const std::uint64_t len = uint_member(v, "byteLength", ptr, 0, limits::max_file_bytes, true);
    if (len == 0)
      fail(error_codes::invalid_gltf, "bufferView byteLength must be at least 1", pointer_join(ptr, "byteLength"));
    if (off + len > c.buffer_lengths[b])
      fail(error_codes::out_of_bounds,
           "bufferView bytes " + std::to_string(off) + "+" + std::to_string(len) + " past the end of buffer " +
               std::to_string(b) + " (" + std::to_string(c.buffer_lengths[b]) + " bytes)",
           ptr);
    if (const json* stride = member(v, "byteStride")) {
      const std::uint64_t s = as_uint(*stride, pointer_join(ptr, "byteStride"), 252);
      if (s < 4 || s % 4 != 0)
        fail(error_codes::invalid_gltf, "byteStride must be a multiple of 4 in [4, 252]",
             pointer_join(ptr, "byteStride"));
    }
    c.view_lengths[i] = len;
    if (const json* ext = member(v, "extensions"); ext && member(*ext, "EXT_meshopt_compression")) any_meshopt = true;
  }
}

void check_accessors(const json& root, const Checked& c) {
  const json& accessors = array_member(root, "accessors");
  const json& views = array_member(root, "bufferViews");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    const std::string ptr = pointer_join("/accessors", i);
    const json& a = accessors[i];
    if (!a.is_object()) fail(error_codes::invalid_gltf, "accessor is not an object", ptr);
    const std::uint64_t ct = uint_member(a, "componentType", ptr, 0, 0xffff, true);
    const std::size_t csize = component_size(ct);
    if (csize == 0)
      fail(error_codes::invalid_gltf, "unknown componentType " + std::to_string(ct),
           pointer_join(ptr, "componentType"));
    const json* type = member(a, "type");
    if (!type || !type->is_string() || component_count(type->get<std::string>()) == 0)
      fail(error_codes::invalid_gltf, "accessor type must be SCALAR, VEC2-4 or MAT2-4", pointer_join(ptr, "type"));
    const std::size_t esize = element_size(type->get<std::string>(), csize);
    const std::uint64_t count = uint_member(a, "count", ptr, 0, limits::max_accessor_count, true);
    if (count == 0) fail(error_codes::invalid_gltf, "accessor count must be at least 1", pointer_join(ptr, "count"));
    if (const json* n = member(a, "normalized"); n && n->is_boolean() && n->get<bool>() && ct == 5126)
      fail(error_codes::invalid_gltf, "a float accessor cannot be normalized", pointer_join(ptr, "normalized"));
    if (member(a, "bufferView")) {
      const std::uint64_t view = index_into(a, "bufferView", ptr, views.size(), "bufferView", true);
      const std::uint64_t off = uint_member(a, "byteOffset", ptr, 0, limits::max_file_bytes);
      const std::uint64_t stride =
          uint_member(views[view], "byteStride", pointer_join("/bufferViews", view), esize, 252);
      if (stride < esize)
        fail(error_codes::invalid_gltf,
             "bufferView byteStride " + std::to_string(stride) + " is smaller than the element (" +
                 std::to_string(esize) + " bytes)",
             ptr);
      const std::uint64_t need = off + stride * (count - 1) + esize;
      if (need > c.view_lengths[view])
        fail(error_codes::out_of_bounds,
             "accessor needs " + std::to_string(need) + " bytes of bufferView " + std::to_string(view) +
                 ", which has " + std::to_string(c.view_lengths[view]),
             ptr);
    }
    if (const json* sparse = member(a, "sparse")) {
      const std::string sp = pointer_join(ptr, "sparse");
      const std::uint64_t scount = uint_member(*sparse, "count", sp, 0, limits::max_accessor_count, true);
      if (scount == 0 || scount > count)
        fail(error_codes::invalid_gltf, "sparse count must be in [1, accessor count]", pointer_join(sp, "count"));
      const json* idx = member(*sparse, "indices");
      const json* val = member(*sparse, "values");
      if (!idx || !val || !idx->is_object() || !val->is_object())
        fail(error_codes::invalid_gltf, "sparse needs indices and values", sp);
      const std::string ip = pointer_join(sp, "indices"), vp = pointer_join(sp, "values");
      const std::uint64_t ict = uint_member(*idx, "componentType", ip, 0, 0xffff, true);
      if (ict != 5121 && ict != 5123 && ict != 5125)
        fail(error_codes::invalid_gltf, "sparse indices must be unsigned byte, short or int",
             pointer_join(ip, "componentType"));
      for (auto [o, p, each] : {std::tuple{idx, ip, component_size(ict)}, std::tuple{val, vp, esize}}) {
        const std::uint64_t view = index_into(*o, "bufferView", p, views.size(), "bufferView", true);
        const std::uint64_t off = uint_member(*o, "byteOffset", p, 0, limits::max_file_bytes);
        if (off + each * scount > c.view_lengths[view])
          fail(error_codes::out_of_bounds,
               "sparse data needs " + std::to_string(off + each * scount) + " bytes of bufferView " +
                   std::to_string(view) + ", which has " + std::to_string(c.view_lengths[view]),
               p);
      }
    }
  }
}

void check_images(Document& doc, const json& root) {
  const json& images = array_member(root, "images");
  const std::size_t nviews = array_member(root, "bufferViews").size();
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string ptr = pointer_join("/images", i);
    const json& im = images[i];
    if (!im.is_object()) fail(error_codes::invalid_gltf, "image is not an object", ptr);
    if (const json* uri = member(im, "uri")) {
      if (!uri->is_string()) fail(error_codes::invalid_gltf, "uri must be a string", pointer_join(ptr, "uri"));
      check_uri_and_read(doc, uri->get<std::string>(), pointer_join(ptr, "uri"), limits::max_image_bytes, 1, false,
                         nullptr);
    } else if (member(im, "bufferView")) {
      index_into(im, "bufferView", ptr, nviews, "bufferView", true);
    }
  }
  const json& textures = array_member(root, "textures");
  for (std::size_t i = 0; i < textures.size(); ++i) {
    const std::string ptr = pointer_join("/textures", i);
    if (!textures[i].is_object()) fail(error_codes::invalid_gltf, "texture is not an object", ptr);
    index_into(textures[i], "source", ptr, images.size(), "image", false);
    index_into(textures[i], "sampler", ptr, array_member(root, "samplers").size(), "sampler", false);
  }
}

void check_attribute_map(const json& attrs, const std::string& ptr, std::size_t naccessors) {
  if (!attrs.is_object()) fail(error_codes::invalid_gltf, "attributes must be an object", ptr);
  for (auto it = attrs.begin(); it != attrs.end(); ++it) {
    const std::string p = pointer_join(ptr, it.key());
    const std::uint64_t a = as_uint(it.value(), p, UINT64_MAX);
    if (a >= naccessors) fail(error_codes::index_out_of_range, "accessor " + std::to_string(a) + " does not exist", p);
  }
}

void check_meshes(Document& doc, json& root) {
  if (array_member(root, "meshes").empty()) return;
  json& meshes = root["meshes"];
  const json& accessors = array_member(root, "accessors");
  const std::size_t nviews = array_member(root, "bufferViews").size();
  const std::size_t nmaterials = array_member(root, "materials").size();
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::string mp = pointer_join("/meshes", m);
    json& mesh = meshes[m];
    if (!mesh.is_object()) fail(error_codes::invalid_gltf, "mesh is not an object", mp);
    const json* prims = member(mesh, "primitives");
    if (!prims || !prims->is_array() || prims->empty())
      fail(error_codes::invalid_gltf, "mesh needs a non-empty primitives array", pointer_join(mp, "primitives"));
    std::optional<std::size_t> target_count;
    for (std::size_t p = 0; p < prims->size(); ++p) {
      const std::string pp = pointer_join(pointer_join(mp, "primitives"), p);
      json& prim = mesh["primitives"][p];
      if (!prim.is_object()) fail(error_codes::invalid_gltf, "primitive is not an object", pp);
      const json* attrs = member(prim, "attributes");
      if (!attrs) fail(error_codes::invalid_gltf, "primitive has no attributes", pp);
      check_attribute_map(*attrs, pointer_join(pp, "attributes"), accessors.size());
      index_into(prim, "indices", pp, accessors.size(), "accessor", false);
      index_into(prim, "material", pp, nmaterials, "material", false);
      if (uint_member(prim, "mode", pp, 4, 0xffff) > 6)
        fail(error_codes::invalid_gltf, "primitive mode must be 0-6", pointer_join(pp, "mode"));
      const json* targets = member(prim, "targets");
      const std::size_t nt = targets ? targets->size() : 0;
      if (targets) {
        if (!targets->is_array())
          fail(error_codes::invalid_gltf, "targets must be an array", pointer_join(pp, "targets"));
        if (nt > limits::max_morph_targets)
          fail(error_codes::too_large, "more than " + std::to_string(limits::max_morph_targets) + " morph targets",
               pointer_join(pp, "targets"));
        for (std::size_t t = 0; t < nt; ++t)
          check_attribute_map((*targets)[t], pointer_join(pointer_join(pp, "targets"), t), accessors.size());
      }
      if (target_count && *target_count != nt)
        fail(error_codes::invalid_gltf, "primitives of one mesh must have the same number of morph targets",
             pointer_join(pp, "targets"));
      target_count = nt;
      // Draco: validated here, then removed from what tinygltf sees (document.cpp's header says why).
      if (json* ext = prim.contains("extensions") ? &prim["extensions"] : nullptr;
          ext && ext->is_object() && ext->contains("KHR_draco_mesh_compression")) {
        const std::string dp = pointer_join(pointer_join(pp, "extensions"), "KHR_draco_mesh_compression");
        const json& d = (*ext)["KHR_draco_mesh_compression"];
        if (!d.is_object()) fail(error_codes::invalid_gltf, "KHR_draco_mesh_compression must be an object", dp);
        DracoPrimitive dprim;
        dprim.mesh = static_cast<std::uint32_t>(m);
        dprim.primitive = static_cast<std::uint32_t>(p);
        dprim.buffer_view = static_cast<std::uint32_t>(index_into(d, "bufferView", dp, nviews, "bufferView", true));
        const json* dattrs = member(d, "attributes");
        if (!dattrs || !dattrs->is_object())
          fail(error_codes::invalid_gltf, "Draco attributes must be an object", pointer_join(dp, "attributes"));
        for (auto it = dattrs->begin(); it != dattrs->end(); ++it) {
          const std::string ap = pointer_join(pointer_join(dp, "attributes"), it.key());
          if (!attrs->contains(it.key()))
            fail(error_codes::invalid_gltf, "Draco attribute " + it.key() + " is not an attribute of the primitive",
                 ap);
          dprim.attributes[it.key()] = static_cast<int>(as_uint(it.value(), ap, 0x7fffffff));
        }
        if (prim.contains("indices")) {
          dprim.indices = static_cast<int>(prim["indices"].get<std::uint64_t>());
          prim.erase("indices");
        }
        doc.draco.push_back(std::move(dprim));
        ext->erase("KHR_draco_mesh_compression");
      }
    }
  }
}

void check_nodes(const json& root) {
  const json& nodes = array_member(root, "nodes");
  const std::size_t nmeshes = array_member(root, "meshes").size();
  std::vector<int> parent(nodes.size(), -1);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string ptr = pointer_join("/nodes", i);
    const json& n = nodes[i];
    if (!n.is_object()) fail(error_codes::invalid_gltf, "node is not an object", ptr);
    index_into(n, "mesh", ptr, nmeshes, "mesh", false);
    for (auto [key, len] : {std::pair{"matrix", std::size_t{16}}, std::pair{"translation", std::size_t{3}},
                            std::pair{"rotation", std::size_t{4}}, std::pair{"scale", std::size_t{3}}}) {
      const json* v = member(n, key);
      if (!v) continue;
      if (!v->is_array() || v->size() != len ||
          !std::all_of(v->begin(), v->end(), [](const json& x) { return x.is_number(); }))
        fail(error_codes::invalid_gltf, std::string(key) + " must be " + std::to_string(len) + " numbers",
             pointer_join(ptr, key));
      for (const json& x : *v)
        if (!std::isfinite(x.get<double>()))
          fail(error_codes::non_finite, std::string(key) + " is not finite", pointer_join(ptr, key));
    }
    if (const json* children = member(n, "children")) {
      if (!children->is_array())
        fail(error_codes::invalid_gltf, "children must be an array", pointer_join(ptr, "children"));
      for (std::size_t k = 0; k < children->size(); ++k) {
        const std::string cp = pointer_join(pointer_join(ptr, "children"), k);
        const std::uint64_t child = as_uint((*children)[k], cp, UINT64_MAX);
        if (child >= nodes.size())
          fail(error_codes::index_out_of_range, "node " + std::to_string(child) + " does not exist", cp);
        if (parent[child] != -1 || child == i)
          fail(error_codes::invalid_gltf, "node " + std::to_string(child) + " has more than one parent", cp);
        parent[child] = static_cast<int>(i);
      }
    }
  }
  // With one parent each, a cycle is a chain that never reaches a root.
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    std::size_t at = i;
    std::uint32_t depth = 0;
    while (parent[at] != -1) {
      at = static_cast<std::size_t>(parent[at]);
      if (++depth > limits::max_node_depth)
        fail(error_codes::invalid_gltf,
             "node hierarchy has a cycle or is deeper than " + std::to_string(limits::max_node_depth),
             pointer_join("/nodes", i));
    }
  }
  const json& scenes = array_member(root, "scenes");
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const std::string sp = pointer_join("/scenes", s);
    if (!scenes[s].is_object()) fail(error_codes::invalid_gltf, "scene is not an object", sp);
    if (const json* sn = member(scenes[s], "nodes")) {
      if (!sn->is_array()) fail(error_codes::invalid_gltf, "scene nodes must be an array", pointer_join(sp, "nodes"));
      for (std::size_t k = 0; k < sn->size(); ++k) {
        const std::string np = pointer_join(pointer_join(sp, "nodes"), k);
        if (as_uint((*sn)[k], np, UINT64_MAX) >= nodes.size())
          fail(error_codes::index_out_of_range, "node does not exist", np);
      }
    }
  }
  index_into(root, "scene", "", scenes.size(), "scene", false);
}

// EXT_meshopt_compression: decode each compressed bufferView into its target buffer, which then
// reaches tinygltf as a file like any other. A fallback buffer (fallback: true) holds nothing but
// what is decoded into it, so it is rebuilt from the decoded views alone: each packed after the
// previous (16-byte aligned), its byteLength cut to the decoded size (count x byteStride). Nothing
// is allocated for a stated byteLength, and the decoded size is checked against what the
// compressed bytes can hold before any allocation.
void decode_meshopt(Document& doc, json& root, Checked& c) {
  const json& buffers = root["buffers"];
  json& views = root["bufferViews"];
  // Source buffers' bytes.
  auto source = [&](std::size_t b, const std::string& ptr) -> const std::vector<std::uint8_t>& {
    if (c.buffer_bytes[b].empty()) {
      if (c.meshopt_fallback[b]) fail(error_codes::meshopt_error, "compressed data is in a fallback buffer", ptr);
      const json* uri = member(buffers[b], "uri");
      charge(c.buffer_lengths[b], "a copy of buffer " + std::to_string(b) + " for the meshopt decoder", ptr);
      if (!uri) {
        c.buffer_bytes[b].assign(doc.bytes.begin() + static_cast<std::ptrdiff_t>(doc.bin_offset),
                                 doc.bytes.begin() + static_cast<std::ptrdiff_t>(doc.bin_offset + c.buffer_lengths[b]));
      } else if (is_data_uri(uri->get<std::string>())) {
        const std::string u = uri->get<std::string>();
        c.buffer_bytes[b] = decode_base64(std::string_view(u).substr(u.find(',') + 1), ptr);
      } else {
        c.buffer_bytes[b] = doc.files.at(tinygltf_path(doc, uri->get<std::string>()));
      }
    }
    return c.buffer_bytes[b];
  };

  // Pass 1: every compressed view, checked, and where its decoded bytes go.
  struct Job {
    std::size_t view = 0;
    std::string ptr;
    std::uint64_t source_buffer = 0, offset = 0, length = 0, stride = 0, count = 0;
    std::uint64_t target_buffer = 0, target_offset = 0;
    std::string mode, filter;
  };
  std::vector<Job> jobs;
  std::vector<std::uint64_t> packed(buffers.size(), 0);  // fallback buffers: bytes laid out so far
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string vp = pointer_join("/bufferViews", i);
    const json* ext = member(views[i], "extensions");
    const json* mo = ext ? member(*ext, "EXT_meshopt_compression") : nullptr;
    const std::uint64_t target = uint_member(views[i], "buffer", vp, 0, UINT64_MAX);
    if (!mo) {
      if (c.meshopt_fallback[target])
        fail(error_codes::meshopt_error,
             "bufferView " + std::to_string(i) + " reads fallback buffer " + std::to_string(target) +
                 " without EXT_meshopt_compression: a fallback buffer has no data of its own",
             vp);
      continue;
    }
    Job j;
    j.view = i;
    j.ptr = pointer_join(pointer_join(vp, "extensions"), "EXT_meshopt_compression");
    j.source_buffer = index_into(*mo, "buffer", j.ptr, buffers.size(), "buffer", true);
    j.offset = uint_member(*mo, "byteOffset", j.ptr, 0, limits::max_file_bytes);
    j.length = uint_member(*mo, "byteLength", j.ptr, 0, limits::max_file_bytes, true);
    j.stride = uint_member(*mo, "byteStride", j.ptr, 0, 256, true);
    j.count = uint_member(*mo, "count", j.ptr, 0, limits::max_accessor_count, true);
    const json* mode = member(*mo, "mode");
    const json* filter = member(*mo, "filter");
    j.mode = mode && mode->is_string() ? mode->get<std::string>() : "";
    j.filter = filter && filter->is_string() ? filter->get<std::string>() : "NONE";
    if (c.meshopt_fallback[j.source_buffer])
      fail(error_codes::meshopt_error, "compressed data is in a fallback buffer", j.ptr);
    if (j.offset + j.length > c.buffer_lengths[j.source_buffer])
      fail(error_codes::out_of_bounds, "compressed bytes past the end of their buffer", j.ptr);
    if (j.stride * j.count > c.view_lengths[i])
      fail(error_codes::out_of_bounds, "decoded data (count x byteStride) larger than the bufferView", j.ptr);
    // meshoptimizer's codecs expand at most ~64:1 (vertex data of one repeated value; index data
    // far less): a count that the compressed bytes cannot hold is refused before allocating it.
    if (j.stride * j.count > 64 * j.length + 4096)
      fail(error_codes::meshopt_error,
           "count x byteStride = " + std::to_string(j.stride * j.count) + " bytes cannot come from " +
               std::to_string(j.length) + " compressed bytes (meshopt expands at most 64:1)",
           j.ptr);
    j.target_buffer = target;
    if (c.meshopt_fallback[target]) {
      j.target_offset = (packed[target] + 15) / 16 * 16;
      packed[target] = j.target_offset + j.stride * j.count;
      views[i]["byteOffset"] = j.target_offset;
      views[i]["byteLength"] = std::max<std::uint64_t>(j.stride * j.count, 1);
      packed[target] = std::max(packed[target], j.target_offset + 1);
    } else {
      j.target_offset = uint_member(views[i], "byteOffset", vp, 0, UINT64_MAX);
    }
    jobs.push_back(std::move(j));
  }

  // Pass 2: target buffers allocated at their final size, then decoded into.
  std::vector<std::vector<std::uint8_t>> decoded(buffers.size());
  std::vector<bool> made(buffers.size(), false);
  for (const Job& j : jobs) {
    std::vector<std::uint8_t>& out = decoded[j.target_buffer];
    if (!made[j.target_buffer]) {
      made[j.target_buffer] = true;
      const bool fallback = c.meshopt_fallback[j.target_buffer];
      const std::uint64_t size = fallback ? packed[j.target_buffer] : c.buffer_lengths[j.target_buffer];
      charge(size, "decoded meshopt buffer " + std::to_string(j.target_buffer), j.ptr);
      if (fallback)
        out.assign(static_cast<std::size_t>(size), 0);
      else
        out = source(j.target_buffer, j.ptr);  // a real buffer keeps its uncompressed views
      out.resize(static_cast<std::size_t>(size));
    }
    const std::vector<std::uint8_t>& src = source(j.source_buffer, j.ptr);
    if (j.offset + j.length > src.size())
      fail(error_codes::out_of_bounds, "compressed bytes past the end of their buffer", j.ptr);
    if (j.target_offset + j.stride * j.count > out.size())
      fail(error_codes::out_of_bounds, "decoded data past the end of its buffer", j.ptr);
    std::uint8_t* dst = out.data() + j.target_offset;
    const unsigned char* data = src.data() + j.offset;
    const std::string& mode_s = j.mode;
    const std::string& filter_s = j.filter;
    const std::size_t count = static_cast<std::size_t>(j.count), stride = static_cast<std::size_t>(j.stride);
    const std::size_t len = static_cast<std::size_t>(j.length);
    const std::string& ptr = j.ptr;
    int rc = -1;
    if (mode_s == "ATTRIBUTES") {
      if (stride == 0 || stride % 4 != 0)
        fail(error_codes::meshopt_error, "ATTRIBUTES byteStride must be a multiple of 4", ptr);
      rc = meshopt_decodeVertexBuffer(dst, count, stride, data, len);
      if (rc == 0) {
        if (filter_s == "OCTAHEDRAL" && (stride == 4 || stride == 8))
          meshopt_decodeFilterOct(dst, count, stride);
        else if (filter_s == "QUATERNION" && stride == 8)
          meshopt_decodeFilterQuat(dst, count, stride);
        else if (filter_s == "EXPONENTIAL" && stride % 4 == 0)
          meshopt_decodeFilterExp(dst, count, stride);
        else if (filter_s != "NONE")
          fail(error_codes::meshopt_error, "filter " + filter_s + " with byteStride " + std::to_string(stride), ptr);
      }
    } else if (mode_s == "TRIANGLES" || mode_s == "INDICES") {
      if (stride != 2 && stride != 4) fail(error_codes::meshopt_error, mode_s + " byteStride must be 2 or 4", ptr);
      if (mode_s == "TRIANGLES" && count % 3 != 0)
        fail(error_codes::meshopt_error, "TRIANGLES count must be a multiple of 3", ptr);
      rc = mode_s == "TRIANGLES" ? meshopt_decodeIndexBuffer(dst, count, stride, data, len)
                                 : meshopt_decodeIndexSequence(dst, count, stride, data, len);
    } else {
      fail(error_codes::meshopt_error, "unknown mode \"" + mode_s + "\"", ptr);
    }
    if (rc != 0)
      fail(error_codes::meshopt_error,
           "meshoptimizer could not decode this bufferView (error " + std::to_string(rc) + ")", ptr);
    views[j.view]["extensions"].erase("EXT_meshopt_compression");
  }
  // Decoded buffers reach tinygltf as files with names no asset can use.
  for (std::size_t b = 0; b < decoded.size(); ++b) {
    if (!made[b]) continue;
    const std::string name = "xf-meshopt-decoded-" + std::to_string(b) + ".bin";
    root["buffers"][b]["uri"] = name;
    if (c.meshopt_fallback[b]) root["buffers"][b]["byteLength"] = decoded[b].size();
    doc.files[tinygltf_path(doc, name)] = std::move(decoded[b]);
  }
}
}  // namespace

namespace {

// Everything after the bytes are in doc.bytes (and doc.glb says whether a .glb was named).
void check_document(Document& doc, const LoadOptions& options) {
  doc.glb = doc.glb || (doc.bytes.size() >= 4 && read_u32(doc.bytes.data()) == glb_magic);
  if (doc.glb) {
    split_glb(doc);
  } else {
    if (doc.bytes.size() > limits::max_json_bytes) fail(error_codes::too_large, "JSON over the cap", "");
    doc.json_offset = 0;
    doc.json_size = doc.bytes.size();
  }
  const char* text = reinterpret_cast<const char*>(doc.bytes.data() + doc.json_offset);
  check_json_depth(text, doc.json_size);
  // Parsed twice (here and by tinygltf), each DOM some ten times the text.
  charge(20 * static_cast<std::uint64_t>(doc.json_size), "the parsed JSON", "");
  doc.json = json::parse(text, text + doc.json_size, nullptr, /*allow_exceptions=*/false);
  if (doc.json.is_discarded()) fail(error_codes::bad_json, "the glTF JSON does not parse", "");
  if (!doc.json.is_object()) fail(error_codes::invalid_gltf, "the glTF JSON is not an object", "");

  check_asset(doc.json);
  check_extensions(doc.json, options, doc);
  Checked c;
  check_buffers(doc, doc.json, c);
  bool any_meshopt = false;
  check_buffer_views(doc.json, c, any_meshopt);
  check_accessors(doc.json, c);
  check_images(doc, doc.json);
  check_meshes(doc, doc.json);
  check_nodes(doc.json);
  if (any_meshopt) {
    decode_meshopt(doc, doc.json, c);
    doc.meshopt = true;
  }
  doc.rewritten = !doc.draco.empty() || doc.meshopt;
  if (doc.rewritten && doc.glb && !doc.json["buffers"].empty() && !doc.json["buffers"][0].contains("uri")) {
    // tinygltf gets re-serialised JSON as a .gltf; the BIN chunk becomes a file it asks us for.
    const std::string name = "xf-glb-bin-chunk.bin";
    doc.json["buffers"][0]["uri"] = name;
    doc.files[tinygltf_path(doc, name)] = std::vector<std::uint8_t>(
        doc.bytes.begin() + static_cast<std::ptrdiff_t>(doc.bin_offset),
        doc.bytes.begin() + static_cast<std::ptrdiff_t>(doc.bin_offset + c.buffer_lengths[0]));
  }
}

}  // namespace

Document read_document(const std::filesystem::path& file, const LoadOptions& options) {
  Document doc;
  doc.path = file;
  doc.folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  doc.base_dir = doc.folder.string();
  doc.bytes = read_whole_file(file, limits::max_file_bytes, "");
  if (doc.bytes.empty()) fail(error_codes::empty_file, "file is empty: " + file.string(), "");
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  doc.glb = ext == ".glb";
  doc.keep_images = options.load_textures;
  check_document(doc, options);
  return doc;
}

Document read_document_from_memory(std::vector<std::uint8_t> bytes, const LoadOptions& options) {
  Document doc;
  doc.from_memory = true;
  doc.path = "<memory>";
  doc.folder = fs::path();
  doc.base_dir = "";
  charge(bytes.size(), "the asset's bytes", "");
  doc.bytes = std::move(bytes);
  if (doc.bytes.empty()) fail(error_codes::empty_file, "no bytes to load", "");
  doc.keep_images = options.load_textures;
  check_document(doc, options);
  return doc;
}

}  // namespace xf::detail
