// Step (a) of loading a plugin (registry.cpp): what the file holds, read without loading it.
#pragma once

#include <cstdint>
#include <string>

namespace wetbed::host {

// A larger file is refused by its size before any byte of it is read.
constexpr std::uintmax_t kMaxPluginFileBytes = std::uintmax_t(256) << 20;

// "" when `file` (a canonical path) is a well-formed 64-bit little-endian ELF shared
// object whose section WB_SECTION defines both the ABI stamp and the entry alias; else
// the one-line reason it is not a loadable wetbed plugin (a failure to read the file
// included: nothing escapes).
std::string inspect_plugin_file(const std::string &file);

}  // namespace wetbed::host
