#pragma once
// Reading glTF accessors out of a tinygltf::Model as floats or indices, with every byte range
// checked against the data actually held (document.cpp checked the declared sizes; this checks
// what tinygltf produced, so the two cannot disagree into an overread).
#include <cstdint>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace xf::detail {

struct FloatArray {
  std::vector<float> values;  // count * components, normalized integers mapped to [-1, 1] / [0, 1]
  std::size_t components = 0;
  std::size_t count = 0;
};

// Dense values of accessor `index` (sparse substitutions applied). `ptr` names it in errors.
FloatArray read_floats(const tinygltf::Model& model, int index, const std::string& ptr);
// Sparse-only view of a morph-target accessor: the substituted elements, or every element when the
// accessor is dense. `indices` ascending.
void read_sparse_or_dense(const tinygltf::Model& model, int index, const std::string& ptr,
                          std::vector<std::uint32_t>& indices, FloatArray& values);
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& ptr);

}  // namespace xf::detail
