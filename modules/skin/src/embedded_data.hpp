#pragma once
// The data files of modules/skin/data/, embedded byte for byte at build time (see
// cmake/embed_files.cmake). Private to the skin module; the public view is xf/skin/spectra.hpp.
#include <cstddef>
#include <string_view>
#include <vector>

namespace xf::skin::detail {

struct EmbeddedFile {
  std::string_view name;  // file name in modules/skin/data/
  const char* data;
  std::size_t size;
};

const std::vector<EmbeddedFile>& embedded_files();

}  // namespace xf::skin::detail
