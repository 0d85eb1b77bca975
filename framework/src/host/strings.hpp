// Text helpers of the plugin host: joining names for messages, splitting the '|', ';'
// and ':' lists that descriptors, fingerprints and WETBED_PLUGIN_PATH carry.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace wetbed::host {

inline std::string join(const std::vector<std::string> &v, const char *sep) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) out += sep;
    out += v[k];
  }
  return out;
}

// Every field, empty ones included ("a||b" -> {"a", "", "b"}).
inline std::vector<std::string> split(const std::string &s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace wetbed::host
