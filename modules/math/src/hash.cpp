#include "xf/math/hash.hpp"

namespace xf {

void Hasher64::bytes(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  while (size >= 8) {
    std::uint64_t word;
    std::memcpy(&word, p, 8);
    mix(word);
    p += 8;
    size -= 8;
  }
  if (size > 0) {
    std::uint64_t word = 0;
    std::memcpy(&word, p, size);
    mix(word ^ (std::uint64_t{size} << 56u));
  }
}

std::uint64_t Hasher64::finish() const {
  std::uint64_t z = state_;
  z = (z ^ (z >> 30u)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27u)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31u);
}

std::uint64_t hash64(const void* data, std::size_t size, std::uint64_t seed) {
  Hasher64 h(seed);
  h.bytes(data, size);
  return h.finish();
}

}  // namespace xf
