#pragma once
// Field listings: the one place a component or resource says what its state is. The same listing
// drives the state hash and snapshot/restore, so the two can never disagree.
//
//   struct Health { float current = 100.0f; float regen_per_s = 1.0f; };
//   constexpr auto xf_fields(const Health*) { return std::tuple{&Health::current, &Health::regen_per_s}; }
//
// `xf_fields` is found by argument-dependent lookup, so it goes in the component's namespace.
// Supported field types: arithmetic types and enums (hashed by bit pattern, never padding), glm
// vectors/matrices/quaternions, std::array, std::vector, std::string, Entity, and other listed
// structs, nested to any depth.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "xf/math/hash.hpp"

namespace xf {

template <class T>
concept Reflected = requires {
  xf_fields(static_cast<const T*>(nullptr));
};

// Thrown by restore() on a buffer that is not a snapshot of this world's layout.
struct SnapshotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Archives. Each has `static constexpr bool reading` and `raw(void*, size)`.
class HashArchive {
 public:
  static constexpr bool reading = false;
  explicit HashArchive(Hasher64& h) : hasher_(h) {}
  void raw(const void* p, std::size_t n) { hasher_.bytes(p, n); }

 private:
  Hasher64& hasher_;
};

class WriteArchive {
 public:
  static constexpr bool reading = false;
  explicit WriteArchive(std::vector<std::byte>& out) : out_(out) {}
  void raw(const void* p, std::size_t n) {
    if (n == 0) return;
    // resize + memcpy rather than insert(): GCC 12 reports a false -Wstringop-overflow on the latter.
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }

 private:
  std::vector<std::byte>& out_;
};

class ReadArchive {
 public:
  static constexpr bool reading = true;
  ReadArchive(const std::byte* data, std::size_t size) : data_(data), size_(size) {}
  void raw(void* p, std::size_t n) {
    if (n > size_ - offset_) throw SnapshotError("xf snapshot: truncated buffer at byte " + std::to_string(offset_));
    std::memcpy(p, data_ + offset_, n);
    offset_ += n;
  }
  // Before allocating `count` elements of at least `min_bytes` each, check the buffer can hold them:
  // a corrupt length never turns into a huge allocation.
  void check_count(std::uint64_t count, std::size_t min_bytes) const {
    if (min_bytes == 0) min_bytes = 1;
    if (count > (size_ - offset_) / min_bytes)
      throw SnapshotError("xf snapshot: element count " + std::to_string(count) + " exceeds the buffer at byte " +
                          std::to_string(offset_));
  }
  [[nodiscard]] std::size_t remaining() const { return size_ - offset_; }

 private:
  const std::byte* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

namespace detail {
template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_glm_vec : std::false_type {};
template <glm::length_t L, class T, glm::qualifier Q>
struct is_glm_vec<glm::vec<L, T, Q>> : std::true_type {};
template <class T>
struct is_glm_mat : std::false_type {};
template <glm::length_t C, glm::length_t R, class T, glm::qualifier Q>
struct is_glm_mat<glm::mat<C, R, T, Q>> : std::true_type {};
template <class T>
struct is_glm_quat : std::false_type {};
template <class T, glm::qualifier Q>
struct is_glm_quat<glm::qua<T, Q>> : std::true_type {};
}  // namespace detail

// io(archive, value): writes, hashes or reads `value` field by field.
template <class Ar, class T>
void io(Ar& ar, T& value) {
  using U = std::remove_const_t<T>;
  if constexpr (std::is_same_v<U, bool>) {
    std::uint8_t b = value ? 1 : 0;
    ar.raw(&b, 1);
    if constexpr (Ar::reading) const_cast<U&>(value) = (b != 0);
  } else if constexpr (std::is_arithmetic_v<U> || std::is_enum_v<U>) {
    ar.raw(const_cast<U*>(&value), sizeof(U));
  } else if constexpr (detail::is_glm_vec<U>::value || detail::is_glm_quat<U>::value) {
    for (glm::length_t i = 0; i < U::length(); ++i) io(ar, const_cast<U&>(value)[i]);
  } else if constexpr (detail::is_glm_mat<U>::value) {
    for (glm::length_t i = 0; i < U::length(); ++i) io(ar, const_cast<U&>(value)[i]);
  } else if constexpr (detail::is_std_array<U>::value) {
    for (auto& element : const_cast<U&>(value)) io(ar, element);
  } else if constexpr (detail::is_std_vector<U>::value || std::is_same_v<U, std::string>) {
    auto& v = const_cast<U&>(value);
    std::uint64_t n = v.size();
    ar.raw(&n, sizeof n);
    using E = typename U::value_type;
    if constexpr (Ar::reading) {
      ar.check_count(n, std::is_arithmetic_v<E> ? sizeof(E) : 1);
      v.resize(static_cast<std::size_t>(n));
    }
    if constexpr (std::is_arithmetic_v<E> && !std::is_same_v<E, bool>) {
      if (n != 0) ar.raw(v.data(), static_cast<std::size_t>(n) * sizeof(E));
    } else {
      for (auto& element : v) io(ar, element);
    }
  } else if constexpr (Reflected<U>) {
    std::apply([&](auto... member) { (io(ar, const_cast<U&>(value).*member), ...); },
               xf_fields(static_cast<const U*>(nullptr)));
  } else {
    static_assert(sizeof(U) == 0, "xf::io: field type has no listing; add xf_fields(const T*) for it");
  }
}

template <class T>
void hash_value(Hasher64& h, const T& value) {
  HashArchive ar(h);
  io(ar, value);
}

}  // namespace xf
