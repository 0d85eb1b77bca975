// VTK XML pieces shared by the writers: the byte-order attribute and the raw appended
// data block (each array a UInt64 byte count followed by its native bytes).
#pragma once

#include <cstdint>
#include <string>

namespace wb::analysis {

constexpr const char *kByteOrder =
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    "BigEndian";
#else
    "LittleEndian";
#endif

// Collects the appended block; array() returns the DataArray tag whose offset is the
// position of the array's UInt64 byte count within that block.
class AppendedBlock {
 public:
  std::string array(const char *type, const char *name, int components, const void *data, size_t bytes,
                    const char *extra = "") {
    std::string tag = std::string("<DataArray type=\"") + type + "\" Name=\"" + name + "\"";
    if (components > 1) tag += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    tag += extra;
    tag += " format=\"appended\" offset=\"" + std::to_string(blob_.size()) + "\"/>\n";
    const uint64_t header = bytes;
    blob_.append(reinterpret_cast<const char *>(&header), sizeof header);
    if (bytes > 0) blob_.append(static_cast<const char *>(data), bytes);
    return tag;
  }
  // The <AppendedData> element: '_' marks the start of the block.
  std::string element() const {
    return "  <AppendedData encoding=\"raw\">\n   _" + blob_ + "\n  </AppendedData>\n";
  }

 private:
  std::string blob_;
};

}  // namespace wb::analysis
