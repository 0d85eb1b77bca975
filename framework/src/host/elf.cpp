// ELF inspection of a plugin file before it is loaded: the structure validated with every
// offset checked against the file size, then the symbols of the "wetbed" section.
//
// Boost 1.74's library_info reads section and symbol names through raw offsets taken
// from the file without bounds checks (a truncated or garbage file reads out of bounds),
// and its symbols() takes names from the LAST string table in the file (usually
// .shstrtab) instead of the symbol table's own (sh_link); it only gets them right by
// the accident of a reused buffer. So the structure is validated here first, every
// offset checked against the file size, after which library_info::sections() is safe;
// and the symbols of a section are read here through sh_link, from .symtab or, in a
// stripped library, .dynsym.
#include "host/elf.hpp"

#include "host/strings.hpp"

#include <wetbed/plugin_abi.h>

#include <boost/dll/library_info.hpp>
#include <boost/filesystem.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace wetbed::host {

namespace {

struct ElfShdr {
  std::uint32_t name, type;
  std::uint64_t flags, addr, offset, size;
  std::uint32_t link, info;
  std::uint64_t addralign, entsize;
};

constexpr std::uint32_t kShtSymtab = 2, kShtStrtab = 3, kShtNobits = 8, kShtDynsym = 11;

template <class T>
T read_le(const std::vector<unsigned char> &d, std::size_t off) {
  T v = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) v = static_cast<T>(v | (static_cast<T>(d[off + b]) << (8 * b)));
  return v;
}

// The file's bytes and its section headers, each section known to lie inside the file.
struct Elf {
  std::vector<unsigned char> d;
  std::vector<ElfShdr> sh;
  std::size_t shstrndx = 0;

  // A string table is safe to read names from when it ends with a NUL byte.
  bool strtab_ok(const ElfShdr &s) const {
    return s.type == kShtStrtab && s.size > 0 && d[s.offset + s.size - 1] == 0;
  }
  std::string str_at(const ElfShdr &s, std::uint64_t off) const {
    return std::string(reinterpret_cast<const char *>(d.data() + s.offset + off));
  }
};

// Reads `path` as a 64-bit little-endian ELF shared object (the only kind this host can
// dlopen on the supported architectures) up to its section headers. Returns a reason or "".
std::string read_headers(const std::string &path, Elf &e) {
  // the size first: the whole file is read below, and no plugin is a gigabyte
  boost::system::error_code ec;
  const auto bytes = boost::filesystem::file_size(path, ec);
  if (ec) return "cannot read file size: " + ec.message();
  if (bytes > kMaxPluginFileBytes)
    return std::to_string(bytes) + " bytes, larger than a plugin may be (" +
           std::to_string(kMaxPluginFileBytes >> 20) + " MiB)";
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot open file";
  // in one read, not byte by byte through a stream iterator: a library with debug
  // information runs to 100 MB (the sanitizer build's), and every run inspects each one
  e.d.resize(static_cast<std::size_t>(bytes));
  f.read(reinterpret_cast<char *>(e.d.data()), static_cast<std::streamsize>(bytes));
  e.d.resize(static_cast<std::size_t>(f.gcount()));  // a file that shrank since its size was read
  const std::vector<unsigned char> &d = e.d;
  const std::uint64_t size = d.size();
  if (size < 64 || d[0] != 0x7f || d[1] != 'E' || d[2] != 'L' || d[3] != 'F') return "not an ELF file";
  if (d[4] != 2) return "not a 64-bit ELF file";
  if (d[5] != 1) return "not a little-endian ELF file";
  const auto e_type = read_le<std::uint16_t>(d, 16);
  if (e_type != 3) return "not an ELF shared library (ELF type " + std::to_string(e_type) + ")";
  const auto shoff = read_le<std::uint64_t>(d, 40);
  const auto shentsize = read_le<std::uint16_t>(d, 58);
  const auto shnum = read_le<std::uint16_t>(d, 60);
  const auto shstrndx = read_le<std::uint16_t>(d, 62);
  if (shnum == 0) return "ELF file has no section headers";
  if (shentsize != 64) return "malformed ELF: section header size " + std::to_string(shentsize);
  if (shoff > size || static_cast<std::uint64_t>(shnum) * 64 > size - shoff)
    return "truncated ELF: section headers beyond end of file";
  if (shstrndx >= shnum) return "malformed ELF: section name table index out of range";
  e.shstrndx = shstrndx;

  e.sh.resize(shnum);
  for (std::size_t k = 0; k < shnum; ++k) {
    const std::size_t o = static_cast<std::size_t>(shoff) + k * 64;
    ElfShdr &s = e.sh[k];
    s = ElfShdr{read_le<std::uint32_t>(d, o),      read_le<std::uint32_t>(d, o + 4),
                read_le<std::uint64_t>(d, o + 8),  read_le<std::uint64_t>(d, o + 16),
                read_le<std::uint64_t>(d, o + 24), read_le<std::uint64_t>(d, o + 32),
                read_le<std::uint32_t>(d, o + 40), read_le<std::uint32_t>(d, o + 44),
                read_le<std::uint64_t>(d, o + 48), read_le<std::uint64_t>(d, o + 56)};
    if (s.type != kShtNobits && (s.offset > size || s.size > size - s.offset))
      return "truncated ELF: section " + std::to_string(k) + " extends beyond end of file";
  }
  return "";
}

// The index of the first section named WB_SECTION (nullopt: none), after checking that
// every section name and every string table can be read. Returns a reason or "".
std::string find_wb_section(const Elf &e, std::optional<std::size_t> &wb_index) {
  const ElfShdr &names = e.sh[e.shstrndx];
  if (!e.strtab_ok(names)) return "malformed ELF: bad section name table";
  for (std::size_t k = 0; k < e.sh.size(); ++k) {
    if (e.sh[k].name >= names.size) return "malformed ELF: section name out of range";
    if (!wb_index && e.str_at(names, e.sh[k].name) == WB_SECTION) wb_index = k;
  }
  for (const auto &s : e.sh)
    if (s.type == kShtStrtab && !e.strtab_ok(s)) return "malformed ELF: unterminated string table";
  return "";
}

// Adds to `syms` the visible symbols that the first symbol table of type `want` defines
// in section `wb_index`; `found` tells whether the file has such a table. Returns a
// reason or "".
std::string read_symbols(const Elf &e, std::uint32_t want, std::optional<std::size_t> wb_index, bool &found,
                         std::vector<std::string> &syms) {
  const std::vector<unsigned char> &d = e.d;
  for (const auto &s : e.sh) {
    if (s.type != want) continue;
    found = true;
    if (s.link >= e.sh.size() || !e.strtab_ok(e.sh[s.link]))
      return "malformed ELF: symbol table without a valid string table";
    if (s.size % 24 != 0 || s.size == 0) return "malformed ELF: bad symbol table size";
    const ElfShdr &strs = e.sh[s.link];
    for (std::uint64_t o = s.offset; o < s.offset + s.size; o += 24) {
      const auto st_name = read_le<std::uint32_t>(d, static_cast<std::size_t>(o));
      const unsigned char st_info = d[static_cast<std::size_t>(o) + 4];
      const unsigned char st_other = d[static_cast<std::size_t>(o) + 5];
      const auto st_shndx = read_le<std::uint16_t>(d, static_cast<std::size_t>(o) + 6);
      const auto st_size = read_le<std::uint64_t>(d, static_cast<std::size_t>(o) + 16);
      if (st_name >= strs.size) return "malformed ELF: symbol name out of range";
      // exported like Boost.DLL counts it: default visibility, not local, non-empty
      const bool visible = (st_other & 0x3) == 0 && (st_info >> 4) != 0 && st_size != 0;
      if (wb_index && visible && st_shndx == *wb_index) {
        std::string nm = e.str_at(strs, st_name);
        if (!nm.empty() && std::find(syms.begin(), syms.end(), nm) == syms.end()) syms.push_back(nm);
      }
    }
    return "";
  }
  return "";
}

// The visible symbols defined in WB_SECTION, or the reason the file is no well-formed
// ELF shared object. Symbols: .symtab when present (it is what library_info reads), else
// .dynsym.
std::string inspect_elf(const std::string &path, std::vector<std::string> &section_symbols) {
  Elf e;
  if (auto r = read_headers(path, e); !r.empty()) return r;
  std::optional<std::size_t> wb_index;
  if (auto r = find_wb_section(e, wb_index); !r.empty()) return r;
  bool have_symtab = false, have_dynsym = false;
  if (auto r = read_symbols(e, kShtSymtab, wb_index, have_symtab, section_symbols); !r.empty()) return r;
  if (!have_symtab) return read_symbols(e, kShtDynsym, wb_index, have_dynsym, section_symbols);
  return "";
}

}  // namespace

namespace {

std::string inspect_uncached(const std::string &file);

}  // namespace

// The verdict depends only on the file's bytes: kept per file identity (device, inode,
// size, modification time), so that a process that builds several registries (the
// checkpoint fuzzer, one per input) reads each library once.
std::string inspect_plugin_file(const std::string &file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return inspect_uncached(file);  // its own message
  const auto id =
      std::make_tuple(static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino),
                      static_cast<std::int64_t>(st.st_size), static_cast<std::int64_t>(st.st_mtim.tv_sec),
                      static_cast<std::int64_t>(st.st_mtim.tv_nsec));
  static std::mutex mutex;
  static std::map<decltype(id), std::string> verdicts;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = verdicts.find(id); it != verdicts.end()) return it->second;
  }
  std::string verdict = inspect_uncached(file);
  const std::lock_guard<std::mutex> lock(mutex);
  verdicts.emplace(id, verdict);
  return verdict;
}

namespace {

std::string inspect_uncached(const std::string &file) {
  std::vector<std::string> syms;
  try {
    if (auto r = inspect_elf(file, syms); !r.empty()) return r;
    // library_info is now known to stay within the file; it is the authority on sections
    const boost::filesystem::path lib_path(file);
    boost::dll::library_info info(lib_path);
    const auto sections = info.sections();
    if (std::find(sections.begin(), sections.end(), WB_SECTION) == sections.end())
      return "not a wetbed plugin: no '" WB_SECTION "' section";
  } catch (const std::exception &e) {
    return std::string("cannot read as a library: ") + e.what();
  }
  auto has = [&](const char *s) { return std::find(syms.begin(), syms.end(), s) != syms.end(); };
  const std::string found = syms.empty() ? "nothing" : join(syms, ", ");
  if (!has(WB_ENTRY_ALIAS))
    return "no entry '" WB_ENTRY_ALIAS "' in section '" WB_SECTION "' (found: " + found + ")";
  if (!has(WB_STAMP_ALIAS))
    return "no ABI stamp '" WB_STAMP_ALIAS "' in section '" WB_SECTION "' (found: " + found + ")";
  return "";
}

}  // namespace

}  // namespace wetbed::host
