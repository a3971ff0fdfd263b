#pragma once
// Internal pieces of the loader shared between its source files (not installed).
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <xf/assets/loader.hpp>

namespace tinygltf {
class Model;
}

namespace xf::detail {

// Thrown inside the loader and turned into LoadResult::error at its top; never escapes load_face.
struct LoadFailure : std::runtime_error {
  LoadError error;
  explicit LoadFailure(LoadError e) : std::runtime_error(e.message), error(std::move(e)) {}
};
[[noreturn]] void fail(std::string code, std::string message, std::string json_pointer = {});

// The per-load memory budget (limits::max_load_bytes): every large allocation the loader makes or
// causes (file bytes, decoded buffers, tinygltf's copies, accessor arrays, the face mesh and its
// topology) is charged before it is made, where its size is known, and a load that would pass the
// cap fails with too_large. Charges are cumulative (a conservative peak). One budget per load, on
// the loading thread; with none active (internal tests) charging is free.
struct LoadBudget {
  std::uint64_t used = 0;
};
class BudgetScope {
 public:
  explicit BudgetScope(LoadBudget& b);
  ~BudgetScope();
  BudgetScope(const BudgetScope&) = delete;
  BudgetScope& operator=(const BudgetScope&) = delete;

 private:
  LoadBudget* previous_;
};
void charge(std::uint64_t bytes, const std::string& what, const std::string& json_pointer);

// A KHR_draco_mesh_compression primitive, taken out of the JSON that tinygltf sees and decoded by
// us (see document.cpp for why).
struct DracoPrimitive {
  std::uint32_t mesh = 0, primitive = 0;
  std::uint32_t buffer_view = 0;
  std::map<std::string, int> attributes;  // glTF attribute name -> Draco unique id
  int indices = -1;                       // the primitive's indices accessor (hidden from tinygltf, which
                                          // insists an indices accessor has a bufferView)
};

// The file after our own validation, with every byte tinygltf may ask for already read (it reads
// nothing from disk itself: its file callbacks serve only `files`).
struct Document {
  std::filesystem::path path, folder;
  bool from_memory = false;  // no folder: relative URIs name files that do not exist
  std::string base_dir;      // folder as the string handed to tinygltf
  bool glb = false;
  std::vector<std::uint8_t> bytes;             // the whole file
  std::size_t json_offset = 0, json_size = 0;  // JSON text inside bytes
  std::size_t bin_offset = 0, bin_size = 0;    // GLB BIN chunk inside bytes (size 0: none)
  nlohmann::json json;
  std::map<std::string, std::vector<std::uint8_t>> files;  // tinygltf path -> contents
  std::vector<DracoPrimitive> draco;
  bool meshopt = false;    // EXT_meshopt_compression decoded into fallback buffers
  bool rewritten = false;  // tinygltf gets `json` re-serialised (draco / meshopt)
  std::vector<std::string> warnings;
  // Each image's encoded bytes (glTF image index -> bytes), kept by tinygltf's image callback for
  // the loader to decode the face's textures; charged to the load's budget as they are kept.
  bool keep_images = true;
  std::map<int, std::vector<std::uint8_t>> image_bytes;
  std::optional<LoadError> image_failure;  // a charge that failed inside the callback
};

Document read_document(const std::filesystem::path& file, const LoadOptions& options);
Document read_document_from_memory(std::vector<std::uint8_t> bytes, const LoadOptions& options);
void parse_with_tinygltf(Document& doc, tinygltf::Model& model);

// Whether a JPEG's Huffman tables (DHT segments) each hold at most 256 codes. Debian's stb_image
// 2.27 does not check this and writes past its table (fixed upstream in 2.28), so a JPEG that fails
// it is never handed to stb (found by the load fuzzer). Non-JPEG bytes pass.
bool jpeg_huffman_tables_fit(const std::uint8_t* bytes, std::size_t size);

// JSON pointer helpers: "/meshes/0/primitives/1".
std::string pointer(std::initializer_list<std::string_view> parts);
std::string pointer_join(const std::string& base, std::string_view part);
std::string pointer_join(const std::string& base, std::size_t index);

}  // namespace xf::detail
