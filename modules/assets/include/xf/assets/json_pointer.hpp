#pragma once
// One reference token of a JSON Pointer (RFC 6901), escaped ("~" -> "~0", "/" -> "~1"): how the
// loader and the FACS data name the place a bad value was found.
#include <string>
#include <string_view>

namespace xf {

inline std::string json_pointer_token(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

}  // namespace xf
