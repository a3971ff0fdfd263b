#include "accessor.hpp"
#include "detail.hpp"  // before tiny_gltf.h (see tinygltf_impl.cpp)

#include <tiny_gltf.h>
#include <algorithm>
#include <cstring>

#include "detail.hpp"

namespace xf::detail {
namespace {

float component_as_float(const std::uint8_t* p, int type, bool normalized) {
  // glTF 2.0 section 3.11: normalized signed values use max(c / (2^(b-1) - 1), -1).
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(static_cast<float>(v) / 127.0f, -1.0f) : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v = *p;
      return normalized ? static_cast<float>(v) / 255.0f : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(static_cast<float>(v) / 32767.0f, -1.0f) : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? static_cast<float>(v) / 65535.0f : static_cast<float>(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? static_cast<float>(static_cast<double>(v) / 4294967295.0) : static_cast<float>(v);
    }
    default:
      return 0.0f;
  }
}

std::uint32_t index_value(const std::uint8_t* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

std::size_t size_of(int type) {
  const int s = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(type));
  return s > 0 ? static_cast<std::size_t>(s) : 0;
}

// Start of `count` elements of `element_bytes` each with `stride` inside bufferView `view` at
// `offset`, after checking the whole range lies in the loaded buffer.
const std::uint8_t* checked_range(const tinygltf::Model& model, int view, std::size_t offset, std::size_t stride,
                                  std::size_t count, std::size_t element_bytes, const std::string& ptr) {
  if (view < 0 || static_cast<std::size_t>(view) >= model.bufferViews.size())
    fail(error_codes::index_out_of_range, "bufferView " + std::to_string(view) + " does not exist", ptr);
  const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(view)];
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model.buffers.size())
    fail(error_codes::index_out_of_range, "buffer " + std::to_string(bv.buffer) + " does not exist", ptr);
  const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(bv.buffer)].data;
  const std::uint64_t need = static_cast<std::uint64_t>(offset) +
                             (count ? static_cast<std::uint64_t>(stride) * (count - 1) + element_bytes : 0);
  if (need > bv.byteLength || bv.byteOffset + bv.byteLength > data.size())
    fail(error_codes::out_of_bounds, "accessor data runs past its bufferView or buffer", ptr);
  return data.data() + bv.byteOffset + offset;
}

const tinygltf::Accessor& accessor_at(const tinygltf::Model& model, int index, const std::string& ptr) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    fail(error_codes::index_out_of_range, "accessor " + std::to_string(index) + " does not exist", ptr);
  return model.accessors[static_cast<std::size_t>(index)];
}

std::size_t components_of(const tinygltf::Accessor& a, const std::string& ptr) {
  const int n = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  // Float MAT4 (a skin's inverse bind matrices) has no column padding: 16 floats an element.
  if (n == 16 && a.type == TINYGLTF_TYPE_MAT4 && a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) return 16;
  if (n <= 0 || n > 4) fail(error_codes::invalid_gltf, "expected a SCALAR or VEC2-4 accessor", ptr);
  return static_cast<std::size_t>(n);
}

void read_elements(const tinygltf::Model& model, int view, std::size_t offset, std::size_t stride_or_zero,
                   std::size_t count, std::size_t comps, int ctype, bool normalized, float* out,
                   const std::string& ptr) {
  const std::size_t csize = size_of(ctype);
  if (csize == 0) fail(error_codes::invalid_gltf, "unknown component type", ptr);
  const std::size_t esize = csize * comps;
  const std::size_t stride = stride_or_zero ? stride_or_zero : esize;
  const std::uint8_t* base = checked_range(model, view, offset, stride, count, esize, ptr);
  if (ctype == TINYGLTF_COMPONENT_TYPE_FLOAT && stride == esize) {
    std::memcpy(out, base, esize * count);
    return;
  }
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t c = 0; c < comps; ++c)
      out[i * comps + c] = component_as_float(base + i * stride + c * csize, ctype, normalized);
}

std::size_t view_stride(const tinygltf::Model& model, int view) {
  if (view < 0 || static_cast<std::size_t>(view) >= model.bufferViews.size()) return 0;
  return model.bufferViews[static_cast<std::size_t>(view)].byteStride;
}

void read_sparse_part(const tinygltf::Model& model, const tinygltf::Accessor& a, std::size_t comps,
                      const std::string& ptr, std::vector<std::uint32_t>& indices, std::vector<float>& values) {
  const auto& sp = a.sparse;
  const std::size_t n = static_cast<std::size_t>(sp.count);
  const std::string ip = pointer_join(pointer_join(ptr, "sparse"), "indices");
  const std::size_t isize = size_of(sp.indices.componentType);
  if (isize == 0 || sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
      sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)
    fail(error_codes::invalid_gltf, "sparse indices must be unsigned", ip);
  const std::uint8_t* ib =
      checked_range(model, sp.indices.bufferView, static_cast<std::size_t>(sp.indices.byteOffset), isize, n, isize, ip);
  charge(static_cast<std::uint64_t>(n) * (sizeof(std::uint32_t) + comps * sizeof(float)), "sparse substitutions", ptr);
  indices.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    indices[i] = index_value(ib + i * isize, sp.indices.componentType);
    if (indices[i] >= a.count)
      fail(error_codes::index_out_of_range,
           "sparse index " + std::to_string(indices[i]) + " past accessor count " + std::to_string(a.count), ip);
    if (i > 0 && indices[i] <= indices[i - 1])
      fail(error_codes::invalid_gltf, "sparse indices must strictly increase", ip);
  }
  values.resize(n * comps);
  read_elements(model, sp.values.bufferView, static_cast<std::size_t>(sp.values.byteOffset), 0, n, comps,
                a.componentType, a.normalized, values.data(), pointer_join(pointer_join(ptr, "sparse"), "values"));
}

}  // namespace

FloatArray read_floats(const tinygltf::Model& model, int index, const std::string& ptr) {
  const tinygltf::Accessor& a = accessor_at(model, index, ptr);
  FloatArray out;
  out.components = components_of(a, ptr);
  out.count = a.count;
  charge(static_cast<std::uint64_t>(out.count) * out.components * sizeof(float), "accessor values", ptr);
  out.values.assign(out.count * out.components, 0.0f);
  if (a.bufferView >= 0)
    read_elements(model, a.bufferView, a.byteOffset, view_stride(model, a.bufferView), out.count, out.components,
                  a.componentType, a.normalized, out.values.data(), ptr);
  if (a.sparse.isSparse) {
    std::vector<std::uint32_t> idx;
    std::vector<float> vals;
    read_sparse_part(model, a, out.components, ptr, idx, vals);
    for (std::size_t i = 0; i < idx.size(); ++i)
      std::copy_n(vals.begin() + static_cast<std::ptrdiff_t>(i * out.components), out.components,
                  out.values.begin() + static_cast<std::ptrdiff_t>(idx[i] * out.components));
  }
  return out;
}

void read_sparse_or_dense(const tinygltf::Model& model, int index, const std::string& ptr,
                          std::vector<std::uint32_t>& indices, FloatArray& values) {
  const tinygltf::Accessor& a = accessor_at(model, index, ptr);
  if (a.sparse.isSparse && a.bufferView < 0) {
    values.components = components_of(a, ptr);
    read_sparse_part(model, a, values.components, ptr, indices, values.values);
    values.count = indices.size();
    return;
  }
  values = read_floats(model, index, ptr);
  indices.resize(values.count);
  for (std::size_t i = 0; i < values.count; ++i) indices[i] = static_cast<std::uint32_t>(i);
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& ptr) {
  const tinygltf::Accessor& a = accessor_at(model, index, ptr);
  if (a.type != TINYGLTF_TYPE_SCALAR || (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                         a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                         a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    fail(error_codes::invalid_gltf, "indices must be unsigned SCALAR", ptr);
  if (a.sparse.isSparse) {
    // Rare but legal: read through the float path would lose precision past 2^24, so do it here.
    fail(error_codes::invalid_gltf, "sparse index accessors are not supported", ptr);
  }
  const std::size_t csize = size_of(a.componentType);
  charge(static_cast<std::uint64_t>(a.count) * sizeof(std::uint32_t), "indices", ptr);
  std::vector<std::uint32_t> out(a.count);
  if (a.bufferView < 0) return out;  // all zero, as the spec says
  const std::size_t stride = view_stride(model, a.bufferView) ? view_stride(model, a.bufferView) : csize;
  const std::uint8_t* base = checked_range(model, a.bufferView, a.byteOffset, stride, a.count, csize, ptr);
  for (std::size_t i = 0; i < a.count; ++i) out[i] = index_value(base + i * stride, a.componentType);
  return out;
}

}  // namespace xf::detail
