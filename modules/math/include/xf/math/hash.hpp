#pragma once
// 64-bit streaming hash for world-state hashing. Deterministic across runs, builds and platforms of
// the same endianness; never std::hash (its values are unspecified and may be salted).
// Construction: each 8-byte word is mixed into the state with a multiply-xorshift step in the style
// of wyhash/splitmix64; the tail is zero-padded with its length mixed in, and finish() avalanches.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>

namespace xf {

class Hasher64 {
 public:
  explicit Hasher64(std::uint64_t seed = 0x9e3779b97f4a7c15ULL) : state_(seed) {}

  void bytes(const void* data, std::size_t size);
  void u64(std::uint64_t v) { mix(v); }
  void string(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  [[nodiscard]] std::uint64_t finish() const;

 private:
  void mix(std::uint64_t v) {
    state_ ^= v + 0x9e3779b97f4a7c15ULL + (state_ << 6u) + (state_ >> 2u);
    state_ *= 0xbf58476d1ce4e5b9ULL;
    state_ ^= state_ >> 31u;
  }
  std::uint64_t state_;
};

// One-shot hash of a byte range.
std::uint64_t hash64(const void* data, std::size_t size, std::uint64_t seed = 0x9e3779b97f4a7c15ULL);

}  // namespace xf
