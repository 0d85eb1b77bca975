// Plugin discovery and loading: the host side of plugin_abi.h.
//
// A file becomes a plugin in three steps, each gating the next, so that a foreign or
// mismatched library is refused before any of its functions is called:
//   (a) inspect the file without loading it: a well-formed ELF shared object whose
//       section "wetbed" holds both Boost.DLL aliases (stamp and entry);
//   (b) dlopen it (RTLD_LAZY | RTLD_LOCAL) and read the ABI stamp, which is plain
//       constant data, and compare ABI major/minor and the build fingerprint;
//   (c) only then call the entry point and check the descriptor it returns.
// dlopen itself runs the library's static initialisers; that is the one piece of
// plugin code that cannot be deferred, which is why plugins are built with hidden
// symbols and keep their initialisers trivial (WB_DEFINE_PLUGIN defines only constants).
//
// Every problem becomes a LoadFailure with a one-line reason; nothing escapes.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <boost/filesystem.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

namespace wetbed {
namespace fs = boost::filesystem;

const char *stage_name(wb_stage stage) {
  switch (stage) {
    case WB_STAGE_CONTACT_NORMAL: return "contact.normal";
    case WB_STAGE_COHESION: return "cohesion";
    case WB_STAGE_CONTACT_TANGENTIAL: return "contact.tangential";
    case WB_STAGE_ROLLING: return "rolling";
    case WB_STAGE_DRAG: return "drag";
    case WB_STAGE_ANALYSIS: return "analysis";
  }
  return "unknown";
}

namespace {

bool valid_stage(int s) {
  return s == WB_STAGE_CONTACT_NORMAL || s == WB_STAGE_COHESION ||
         s == WB_STAGE_CONTACT_TANGENTIAL || s == WB_STAGE_ROLLING || s == WB_STAGE_DRAG ||
         s == WB_STAGE_ANALYSIS;
}

bool is_pair_stage(wb_stage s) {
  return s == WB_STAGE_CONTACT_NORMAL || s == WB_STAGE_COHESION ||
         s == WB_STAGE_CONTACT_TANGENTIAL || s == WB_STAGE_ROLLING;
}

const char *param_type_name(int t) {
  switch (t) {
    case WB_PARAM_NUMBER: return "number";
    case WB_PARAM_INTEGER: return "integer";
    case WB_PARAM_BOOL: return "bool";
    case WB_PARAM_STRING: return "string";
    case WB_PARAM_NUMBER_LIST: return "number_list";
    case WB_PARAM_INTEGER_LIST: return "integer_list";
  }
  return nullptr;
}

bool is_numeric_type(wb_param_type t) {
  return t == WB_PARAM_NUMBER || t == WB_PARAM_INTEGER || t == WB_PARAM_NUMBER_LIST ||
         t == WB_PARAM_INTEGER_LIST;
}

std::string join(const std::vector<std::string> &v, const char *sep) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) out += sep;
    out += v[k];
  }
  return out;
}

std::vector<std::string> split(const std::string &s, char sep) {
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

// Libraries stay loaded for the life of the process (design.md §3): model descriptors
// and their strings are referenced from resolved scenes and instances long after a
// registry is gone, and unloading code that may have registered thread-local
// destructors or atexit handlers is a classic crash at exit. This list is deliberately
// never destroyed.
void keep_loaded(const std::shared_ptr<boost::dll::shared_library> &lib) {
  static std::mutex mu;
  static auto *kept = new std::vector<std::shared_ptr<boost::dll::shared_library>>();
  std::lock_guard<std::mutex> lock(mu);
  kept->push_back(lib);
}

// ---- step (a): what the file holds, read without loading it --------------------------
//
// Boost 1.74's library_info reads section and symbol names through raw offsets taken
// from the file without bounds checks (a truncated or garbage file reads out of bounds),
// and its symbols() takes names from the LAST string table in the file (usually
// .shstrtab) instead of the symbol table's own (sh_link); it only gets them right by
// the accident of a reused buffer. So the structure is validated here first, every
// offset checked against the file size, after which library_info::sections() is safe;
// and the symbols of a section are read here through sh_link, from .symtab or, in a
// stripped library, .dynsym.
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
  for (std::size_t b = 0; b < sizeof(T); ++b)
    v = static_cast<T>(v | (static_cast<T>(d[off + b]) << (8 * b)));
  return v;
}

struct ElfSummary {
  std::vector<std::string> sections;
  std::vector<std::string> section_symbols;  // visible symbols defined in WB_SECTION
  bool has_section = false;
};

// Reads `path` as a 64-bit little-endian ELF shared object (the only kind this host can
// dlopen on the supported architectures). Returns an error reason or "".
std::string inspect_elf(const std::string &path, ElfSummary &out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot open file";
  std::vector<unsigned char> d((std::istreambuf_iterator<char>(f)),
                               std::istreambuf_iterator<char>());
  const std::uint64_t size = d.size();
  if (size < 64 || d[0] != 0x7f || d[1] != 'E' || d[2] != 'L' || d[3] != 'F')
    return "not an ELF file";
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

  std::vector<ElfShdr> sh(shnum);
  for (std::size_t k = 0; k < shnum; ++k) {
    const std::size_t o = static_cast<std::size_t>(shoff) + k * 64;
    sh[k] = ElfShdr{read_le<std::uint32_t>(d, o),      read_le<std::uint32_t>(d, o + 4),
                    read_le<std::uint64_t>(d, o + 8),  read_le<std::uint64_t>(d, o + 16),
                    read_le<std::uint64_t>(d, o + 24), read_le<std::uint64_t>(d, o + 32),
                    read_le<std::uint32_t>(d, o + 40), read_le<std::uint32_t>(d, o + 44),
                    read_le<std::uint64_t>(d, o + 48), read_le<std::uint64_t>(d, o + 56)};
    if (sh[k].type != kShtNobits && (sh[k].offset > size || sh[k].size > size - sh[k].offset))
      return "truncated ELF: section " + std::to_string(k) + " extends beyond end of file";
  }
  // A string table is safe to read names from when it ends with a NUL byte.
  auto strtab_ok = [&](const ElfShdr &s) {
    return s.type == kShtStrtab && s.size > 0 && d[s.offset + s.size - 1] == 0;
  };
  auto str_at = [&](const ElfShdr &s, std::uint64_t off) {
    return std::string(reinterpret_cast<const char *>(d.data() + s.offset + off));
  };
  const ElfShdr &names = sh[shstrndx];
  if (!strtab_ok(names)) return "malformed ELF: bad section name table";
  std::size_t wb_index = 0;
  for (std::size_t k = 0; k < shnum; ++k) {
    if (sh[k].name >= names.size) return "malformed ELF: section name out of range";
    out.sections.push_back(str_at(names, sh[k].name));
    if (out.sections.back() == WB_SECTION && !out.has_section) {
      out.has_section = true;
      wb_index = k;
    }
  }
  for (const auto &s : sh)
    if (s.type == kShtStrtab && !strtab_ok(s)) return "malformed ELF: unterminated string table";

  // Symbols: .symtab when present (it is what library_info reads), else .dynsym.
  auto read_symbols = [&](std::uint32_t want, bool &found) -> std::string {
    for (const auto &s : sh) {
      if (s.type != want) continue;
      found = true;
      if (s.link >= shnum || !strtab_ok(sh[s.link]))
        return "malformed ELF: symbol table without a valid string table";
      if (s.size % 24 != 0 || s.size == 0) return "malformed ELF: bad symbol table size";
      const ElfShdr &strs = sh[s.link];
      for (std::uint64_t o = s.offset; o < s.offset + s.size; o += 24) {
        const auto st_name = read_le<std::uint32_t>(d, static_cast<std::size_t>(o));
        const unsigned char st_info = d[static_cast<std::size_t>(o) + 4];
        const unsigned char st_other = d[static_cast<std::size_t>(o) + 5];
        const auto st_shndx = read_le<std::uint16_t>(d, static_cast<std::size_t>(o) + 6);
        const auto st_size = read_le<std::uint64_t>(d, static_cast<std::size_t>(o) + 16);
        if (st_name >= strs.size) return "malformed ELF: symbol name out of range";
        // exported like Boost.DLL counts it: default visibility, not local, non-empty
        const bool visible = (st_other & 0x3) == 0 && (st_info >> 4) != 0 && st_size != 0;
        if (out.has_section && visible && st_shndx == wb_index) {
          std::string nm = str_at(strs, st_name);
          if (!nm.empty() &&
              std::find(out.section_symbols.begin(), out.section_symbols.end(), nm) ==
                  out.section_symbols.end())
            out.section_symbols.push_back(nm);
        }
      }
      return "";
    }
    return "";
  };
  bool have_symtab = false, have_dynsym = false;
  if (auto r = read_symbols(kShtSymtab, have_symtab); !r.empty()) return r;
  if (!have_symtab) {
    if (auto r = read_symbols(kShtDynsym, have_dynsym); !r.empty()) return r;
  }
  return "";
}

// ---- step (c): the descriptor ------------------------------------------------------------
bool finite_or_inf(double v) { return !std::isnan(v); }

// Checks one default value against its parameter's type, range and choices.
std::string check_value(const wb_param &p, const nlohmann::json &v) {
  auto in_range = [&](double x) {
    if (std::isnan(x)) return false;
    if (p.min_exclusive ? !(x > p.min) : !(x >= p.min)) return false;
    if (p.max_exclusive ? !(x < p.max) : !(x <= p.max)) return false;
    return true;
  };
  auto range_text = [&] {
    std::ostringstream s;
    s << (p.min_exclusive ? "(" : "[") << p.min << ", " << p.max << (p.max_exclusive ? ")" : "]");
    return s.str();
  };
  auto check_number = [&](const nlohmann::json &x, bool integer) -> std::string {
    if (integer ? !x.is_number_integer() : !x.is_number()) return integer ? "not an integer" : "not a number";
    const double val = x.get<double>();
    if (!in_range(val)) return "outside " + range_text();
    return "";
  };
  switch (p.type) {
    case WB_PARAM_NUMBER: return check_number(v, false);
    case WB_PARAM_INTEGER: return check_number(v, true);
    case WB_PARAM_BOOL: return v.is_boolean() ? "" : "not a bool";
    case WB_PARAM_STRING: {
      if (!v.is_string()) return "not a string";
      if (p.choices) {
        const auto allowed = split(p.choices, '|');
        if (std::find(allowed.begin(), allowed.end(), v.get<std::string>()) == allowed.end())
          return "not one of " + std::string(p.choices);
      }
      return "";
    }
    case WB_PARAM_NUMBER_LIST:
    case WB_PARAM_INTEGER_LIST: {
      if (!v.is_array()) return "not an array";
      for (const auto &x : v)
        if (auto r = check_number(x, p.type == WB_PARAM_INTEGER_LIST); !r.empty())
          return "element " + x.dump() + " " + r;
      return "";
    }
  }
  return "unknown type";
}

std::string check_params(const wb_model_desc &m) {
  if (m.n_params > 0 && !m.params) return "n_params is " + std::to_string(m.n_params) + " but params is NULL";
  std::set<std::string> seen;
  for (std::size_t k = 0; k < m.n_params; ++k) {
    const wb_param &p = m.params[k];
    const std::string where = "parameter #" + std::to_string(k);
    if (!p.name || !*p.name) return where + " has no name";
    const std::string pn = "parameter '" + std::string(p.name) + "'";
    if (!seen.insert(p.name).second) return pn + " is declared twice";
    if (!param_type_name(p.type)) return pn + " has invalid type " + std::to_string(static_cast<int>(p.type));
    if (is_numeric_type(p.type)) {
      if (!finite_or_inf(p.min) || !finite_or_inf(p.max) || p.min > p.max)
        return pn + " has an empty or invalid range";
    }
    if (p.choices && p.type != WB_PARAM_STRING) return pn + " has choices but is not a string";
    if (p.required && p.default_json) return pn + " is required but has a default";
    if (!p.required && !p.default_json) return pn + " is optional but has no default";
    if (p.default_json) {
      const auto v = nlohmann::json::parse(p.default_json, nullptr, false);
      if (v.is_discarded())
        return pn + " default '" + std::string(p.default_json) + "' is not valid JSON";
      // a null default means "not set": the model falls back to another value (documented)
      if (!v.is_null())
        if (auto r = check_value(p, v); !r.empty())
          return pn + " default " + v.dump() + " is " + r;
    }
  }
  return "";
}

std::string check_model(const wb_model_desc &m, std::size_t index) {
  if (!m.name || !*m.name) return "model #" + std::to_string(index) + " has no name";
  const std::string mn = "model '" + std::string(m.name) + "'";
  if (!m.version || !*m.version) return mn + " has no version";
  if (!valid_stage(static_cast<int>(m.stage)))
    return mn + " has invalid stage " + std::to_string(static_cast<int>(m.stage));
  if (!m.create || !m.destroy) return mn + " lacks create/destroy";
  if (is_pair_stage(m.stage) && !m.compute_pairs)
    return mn + " is a " + stage_name(m.stage) + " model without compute_pairs";
  if (m.stage == WB_STAGE_COHESION && !(m.fields_read & WB_FIELD_BRIDGE))
    return mn + " is a cohesion model that does not declare WB_FIELD_BRIDGE (it could not see its bridges)";
  if (m.stage == WB_STAGE_ANALYSIS && !m.analyze) return mn + " is an analysis model without analyze";
  if (m.stage == WB_STAGE_DRAG && !m.compute_particles)
    return mn + " is a drag model without compute_particles";
  if ((m.get_state == nullptr) != (m.set_state == nullptr))
    return mn + " has only one of get_state/set_state";
  if (m.n_knobs > 0 && !m.knobs) return mn + ": n_knobs is set but knobs is NULL";
  for (std::size_t k = 0; k < m.n_knobs; ++k)
    if (!m.knobs[k].param || !*m.knobs[k].param) return mn + ": knob #" + std::to_string(k) + " names no parameter";
  if (auto r = check_params(m); !r.empty()) return mn + ": " + r;
  return "";
}

std::string hard_part(const std::string &fp) { return fp.substr(0, fp.find('|')); }
std::string soft_part(const std::string &fp) {
  const auto bar = fp.find('|');
  return bar == std::string::npos ? std::string() : fp.substr(bar + 1);
}
// The informational fields agree when every key both sides report has the same value.
// "na" means the side could not tell: plugin_abi.h tests _GLIBCXX_USE_CXX11_ABI, which
// is only defined once a C++ standard header has been included, so a plugin that
// includes plugin_abi.h first reports "glibcxx11abi=na" while its ABI is the same.
bool soft_parts_agree(const std::string &a, const std::string &b) {
  auto fields = [](const std::string &s) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto &kv : split(s, ';')) {
      const auto eq = kv.find('=');
      out.emplace_back(kv.substr(0, eq), eq == std::string::npos ? "" : kv.substr(eq + 1));
    }
    return out;
  };
  const auto fa = fields(a), fb = fields(b);
  for (const auto &[ka, va] : fa)
    for (const auto &[kb, vb] : fb)
      if (ka == kb && va != vb && va != "na" && vb != "na") return false;
  return true;
}

nlohmann::json param_json(const wb_param &p) {
  nlohmann::json j;
  j["name"] = p.name;
  j["type"] = param_type_name(p.type) ? param_type_name(p.type) : "unknown";
  j["unit"] = p.unit ? p.unit : "";
  if (is_numeric_type(p.type)) {
    if (std::isfinite(p.min)) j["min"] = p.min;
    if (std::isfinite(p.max)) j["max"] = p.max;
    j["min_exclusive"] = p.min_exclusive != 0;
    j["max_exclusive"] = p.max_exclusive != 0;
  }
  j["required"] = p.required != 0;
  j["default"] = param_default(p);
  if (p.choices) j["choices"] = split(p.choices, '|');
  j["doc"] = p.doc ? p.doc : "";
  return j;
}

nlohmann::json model_json(const LoadedModel &lm) {
  const wb_model_desc &m = *lm.desc;
  nlohmann::json j;
  j["name"] = m.name;
  j["version"] = m.version;
  j["stage"] = stage_name(m.stage);
  j["family"] = lm.family;
  j["library"] = lm.library_path;
  j["doc"] = m.doc ? m.doc : "";
  j["params"] = nlohmann::json::array();
  for (std::size_t k = 0; k < m.n_params; ++k) j["params"].push_back(param_json(m.params[k]));
  nlohmann::json fields = nlohmann::json::array();
  for (unsigned bit = 0; bit < 32; ++bit) {
    const std::uint32_t mask = 1u << bit;
    if (!(m.fields_read & mask)) continue;
    if (mask == WB_FIELD_ROLLING_VELOCITY) fields.push_back("rolling_velocity");
    else if (mask == WB_FIELD_LIQUID) fields.push_back("liquid");
    else fields.push_back("bit" + std::to_string(bit));
  }
  j["fields_read"] = fields;
  j["history_slots"] = m.history_slots;
  j["knobs"] = nlohmann::json::array();
  for (std::size_t k = 0; k < m.n_knobs; ++k)
    j["knobs"].push_back({{"param", m.knobs[k].param}, {"doc", m.knobs[k].doc ? m.knobs[k].doc : ""}});
  return j;
}

}  // namespace

nlohmann::json param_default(const wb_param &p) {
  if (!p.default_json) return nullptr;
  auto v = nlohmann::json::parse(p.default_json, nullptr, false);
  return v.is_discarded() ? nlohmann::json(nullptr) : v;
}

PluginRegistry::PluginRegistry() = default;
// Libraries are also held by keep_loaded(), so destroying a registry never unloads code
// that a live ModelInstance or a resolved scene still points into.
PluginRegistry::~PluginRegistry() = default;

std::vector<std::string> PluginRegistry::default_search_paths() {
  std::vector<std::string> out;
  std::vector<fs::path> seen;
  auto add = [&](const std::string &dir, bool must_exist) {
    if (dir.empty()) return;
    boost::system::error_code ec;
    const bool exists = fs::is_directory(dir, ec);
    if (must_exist && !exists) return;
    if (exists) {
      const fs::path c = fs::canonical(dir, ec);
      if (!ec) {
        if (std::find(seen.begin(), seen.end(), c) != seen.end()) return;
        seen.push_back(c);
      }
    }
    out.push_back(dir);
  };
  // User folders are listed even when missing, so a typo shows up as "folder not found".
  if (const char *env = std::getenv("WETBED_PLUGIN_PATH"))
    for (const auto &d : split(env, ':')) add(d, false);

  // Where this libwetbed lives decides between the build tree and an install: an
  // installed copy must not pick up the plugins of a build tree that still exists (two
  // definitions of every model), and a build must not pick up an older install.
  fs::path libdir;
  try {
    libdir = boost::dll::this_line_location().parent_path();
  } catch (const std::exception &) {
    // location unknown: fall back to the compile-time folders below
  }
  bool in_build_tree = true;
#ifdef WETBED_BUILD_PLUGIN_DIR
  {
    // the build puts libwetbed in <build>/lib and plugins in <build>/plugins
    boost::system::error_code ec1, ec2;
    const fs::path build_lib = fs::canonical(fs::path(WETBED_BUILD_PLUGIN_DIR).parent_path() / "lib", ec1);
    const fs::path here = fs::canonical(libdir, ec2);
    in_build_tree = libdir.empty() || ec2 || (!ec1 && build_lib == here);
  }
  if (in_build_tree) add(WETBED_BUILD_PLUGIN_DIR, true);
#endif
  if (!in_build_tree || libdir.empty()) {
#ifdef WETBED_INSTALL_PLUGIN_DIR
    add(WETBED_INSTALL_PLUGIN_DIR, true);
#endif
    // A relocated install: <libdir>/libwetbed.so next to <libdir>/wetbed/plugins, and
    // <prefix>/bin/wetbed next to <prefix>/lib/wetbed/plugins.
    if (!libdir.empty()) add((libdir / "wetbed" / "plugins").string(), true);
    try {
      const fs::path exe = boost::dll::program_location();
      add((exe.parent_path() / ".." / "lib" / "wetbed" / "plugins").lexically_normal().string(), true);
    } catch (const std::exception &) {
      // no /proc/self/exe: nothing to add
    }
  }
  return out;
}

void PluginRegistry::load_directories(const std::vector<std::string> &dirs) {
  for (const auto &dir : dirs) {
    boost::system::error_code ec;
    const fs::path canon = fs::weakly_canonical(dir, ec);
    const std::string key = ec ? dir : canon.string();
    if (std::find(searched_.begin(), searched_.end(), key) != searched_.end()) continue;
    searched_.push_back(key);
    if (!fs::exists(dir, ec)) {
      failures_.push_back({dir, "folder not found"});
      continue;
    }
    if (!fs::is_directory(dir, ec)) {
      failures_.push_back({dir, "not a folder"});
      continue;
    }
    std::vector<fs::path> files;
    try {
      for (const auto &e : fs::directory_iterator(dir)) {
        if (e.path().extension() == ".so" && fs::is_regular_file(e.status())) files.push_back(e.path());
      }
    } catch (const std::exception &e) {
      failures_.push_back({dir, std::string("cannot list folder: ") + e.what()});
      continue;
    }
    // Directory order is arbitrary; name order makes "first wins" reproducible.
    std::sort(files.begin(), files.end());
    for (const auto &f : files) load_library(f.string());
  }
}

bool PluginRegistry::load_library(const std::string &path) {
  boost::system::error_code ec;
  const fs::path canon = fs::canonical(path, ec);
  if (ec) {
    failures_.push_back({path, "file not found"});
    return false;
  }
  const std::string file = canon.string();
  auto contributed = [&] {
    return std::any_of(models_.begin(), models_.end(),
                       [&](const LoadedModel &m) { return m.library_path == file; });
  };
  if (std::find(loaded_paths_.begin(), loaded_paths_.end(), file) != loaded_paths_.end())
    return contributed();
  loaded_paths_.push_back(file);
  auto fail = [&](const std::string &reason) {
    failures_.push_back({file, reason});
    spdlog::debug("plugin {} not loaded: {}", file, reason);
    return false;
  };

  // (a) the file, read without loading it
  ElfSummary elf;
  try {
    if (auto r = inspect_elf(file, elf); !r.empty()) return fail(r);
    // library_info is now known to stay within the file; it is the authority on sections
    boost::dll::library_info info(canon);
    const auto sections = info.sections();
    if (std::find(sections.begin(), sections.end(), WB_SECTION) == sections.end())
      return fail("not a wetbed plugin: no '" WB_SECTION "' section");
  } catch (const std::exception &e) {
    return fail(std::string("cannot read as a library: ") + e.what());
  }
  const auto &syms = elf.section_symbols;
  auto has = [&](const char *s) { return std::find(syms.begin(), syms.end(), s) != syms.end(); };
  const std::string found = syms.empty() ? "nothing" : join(syms, ", ");
  if (!has(WB_ENTRY_ALIAS))
    return fail("no entry '" WB_ENTRY_ALIAS "' in section '" WB_SECTION "' (found: " + found + ")");
  if (!has(WB_STAMP_ALIAS))
    return fail("no ABI stamp '" WB_STAMP_ALIAS "' in section '" WB_SECTION "' (found: " + found + ")");

  // (b) load, and read the stamp: plain data, no plugin function runs
  std::shared_ptr<boost::dll::shared_library> lib;
  wb_abi_stamp stamp{};
  try {
    lib = std::make_shared<boost::dll::shared_library>(
        canon, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
    stamp = lib->get_alias<const wb_abi_stamp>(WB_STAMP_ALIAS);
  } catch (const std::exception &e) {
    return fail(std::string("cannot load: ") + e.what());
  }
  keep_loaded(lib);
  const std::string fp(stamp.fingerprint, strnlen(stamp.fingerprint, sizeof stamp.fingerprint));
  if (stamp.abi_major != WB_ABI_MAJOR)
    return fail("ABI major version " + std::to_string(stamp.abi_major) + " does not match the host's " +
                std::to_string(WB_ABI_MAJOR) + " (rebuild the plugin against this wetbed)");
  if (stamp.abi_minor > WB_ABI_MINOR)
    return fail("ABI version " + std::to_string(stamp.abi_major) + "." + std::to_string(stamp.abi_minor) +
                " is newer than the host's " + std::to_string(WB_ABI_MAJOR) + "." +
                std::to_string(WB_ABI_MINOR) + " (update wetbed)");
  const std::string host_fp = WB_BUILD_FINGERPRINT;
  if (hard_part(fp) != hard_part(host_fp))
    return fail("build fingerprint mismatch: plugin '" + hard_part(fp) + "', host '" +
                hard_part(host_fp) + "'");
  if (!soft_parts_agree(soft_part(fp), soft_part(host_fp)))
    spdlog::warn("plugin {} was built with '{}', the host with '{}' (informational: only C crosses "
                 "the boundary)",
                 file, soft_part(fp), soft_part(host_fp));

  // (c) the entry point and its descriptor
  const wb_plugin_desc *desc = nullptr;
  try {
    auto &entry = lib->get_alias<const wb_plugin_desc *()>(WB_ENTRY_ALIAS);
    desc = entry();
  } catch (const std::exception &e) {
    return fail(std::string("entry point failed: ") + e.what());
  } catch (...) {
    return fail("entry point threw a non-standard exception");
  }
  if (!desc) return fail("entry point returned no descriptor");
  if (desc->abi_major != stamp.abi_major || desc->abi_minor != stamp.abi_minor)
    return fail("descriptor ABI " + std::to_string(desc->abi_major) + "." + std::to_string(desc->abi_minor) +
                " differs from the stamp's " + std::to_string(stamp.abi_major) + "." +
                std::to_string(stamp.abi_minor));
  if (!desc->library || !*desc->library) return fail("descriptor has no family name");
  if (desc->n_models == 0 || !desc->models) return fail("library declares no models");
  // The descriptors are read with the plugin's own stride: a plugin built against an
  // older minor has a shorter wb_model_desc, whose missing fields read as zero here.
  constexpr std::size_t kMinDescSize = offsetof(wb_model_desc, analyze) + sizeof(void *);
  if (desc->model_desc_size < kMinDescSize)
    return fail("descriptor states a model descriptor size of " + std::to_string(desc->model_desc_size) +
                " bytes, less than the " + std::to_string(kMinDescSize) + " of ABI " +
                std::to_string(WB_ABI_MAJOR) + ".0");
  std::vector<std::shared_ptr<const wb_model_desc>> copies;
  for (std::size_t k = 0; k < desc->n_models; ++k) {
    auto m = std::make_shared<wb_model_desc>();
    std::memcpy(static_cast<void *>(m.get()),
                reinterpret_cast<const char *>(desc->models) + k * desc->model_desc_size,
                std::min(desc->model_desc_size, sizeof(wb_model_desc)));
    copies.push_back(std::move(m));
  }
  std::set<std::string> names;
  for (std::size_t k = 0; k < copies.size(); ++k) {
    if (auto r = check_model(*copies[k], k); !r.empty()) return fail(r);
    if (!names.insert(copies[k]->name).second)
      return fail("model '" + std::string(copies[k]->name) + "' is defined twice in this library");
  }

  bool any = false;
  for (auto &m : copies) {
    if (const LoadedModel *prev = find(m->name)) {
      failures_.push_back({file, "model '" + std::string(m->name) + "' is already defined by " +
                                     prev->library_path + "; this definition is ignored"});
      continue;
    }
    LoadedModel lm;
    lm.desc = m.get();
    lm.desc_copy = m;
    lm.library_path = file;
    lm.family = desc->library;
    lm.library = lib;
    models_.push_back(std::move(lm));
    any = true;
  }
  spdlog::debug("plugin {} loaded ({} models)", file, desc->n_models);
  return any;
}

const LoadedModel *PluginRegistry::find(std::string_view name) const {
  for (const auto &m : models_)
    if (name == m.desc->name) return &m;
  return nullptr;
}

std::vector<const LoadedModel *> PluginRegistry::models(std::optional<wb_stage> stage) const {
  std::vector<const LoadedModel *> out;
  for (const auto &m : models_)
    if (!stage || m.desc->stage == *stage) out.push_back(&m);
  return out;
}

std::string PluginRegistry::unknown_model_message(std::string_view name,
                                                  std::optional<wb_stage> stage) const {
  const std::string n(name);
  const std::string what = stage ? std::string(stage_name(*stage)) + " model" : std::string("model");
  std::vector<std::string> candidates;
  for (const auto *m : models(stage)) candidates.push_back(m->desc->name);
  std::string msg;
  const LoadedModel *other = find(name);
  if (other && stage && other->desc->stage != *stage) {
    const std::string is = stage_name(other->desc->stage);
    msg = "'" + n + "' is " + (is[0] == 'a' ? "an " : "a ") + is + " model, not " +
          (what[0] == 'a' ? "an " : "a ") + what;
  } else {
    msg = "unknown " + what + " '" + n + "'";
    if (auto s = did_you_mean(n, candidates); !s.empty()) msg += "; did you mean '" + s + "'?";
  }
  msg += msg.back() == '?' ? " " : "; ";
  msg += "available " + what + "s: " + (candidates.empty() ? std::string("none") : join(candidates, ", "));
  if (models_.empty()) msg += "; searched: " + (searched_.empty() ? std::string("nothing") : join(searched_, ", "));
  if (!failures_.empty()) {
    std::vector<std::string> f;
    for (const auto &x : failures_) f.push_back(x.path + ": " + x.reason);
    msg += "; libraries that failed to load: " + join(f, "; ");
  }
  return msg;
}

nlohmann::json PluginRegistry::to_json() const {
  nlohmann::json j;
  j["host"] = {{"abi_major", WB_ABI_MAJOR}, {"abi_minor", WB_ABI_MINOR}, {"fingerprint", WB_BUILD_FINGERPRINT}};
  std::vector<const LoadedModel *> sorted = models();
  std::stable_sort(sorted.begin(), sorted.end(), [](const LoadedModel *a, const LoadedModel *b) {
    if (a->desc->stage != b->desc->stage) return a->desc->stage < b->desc->stage;
    return std::strcmp(a->desc->name, b->desc->name) < 0;
  });
  j["models"] = nlohmann::json::array();
  for (const auto *m : sorted) j["models"].push_back(model_json(*m));
  j["failures"] = nlohmann::json::array();
  for (const auto &f : failures_) j["failures"].push_back({{"path", f.path}, {"reason", f.reason}});
  j["searched"] = searched_;
  return j;
}

std::optional<nlohmann::json> PluginRegistry::describe(std::string_view name) const {
  const LoadedModel *m = find(name);
  if (!m) return std::nullopt;
  return model_json(*m);
}

ModelInstance::ModelInstance(const LoadedModel &model, const nlohmann::json &params,
                             const wb_host *host)
    : model_(model) {
  wb_error err{};
  int rc = 1;
  const std::string text = params.dump();
  try {
    rc = model_.desc->create(text.c_str(), host, &self_, &err);
  } catch (...) {
    // an exception crossing the C boundary is a plugin bug; report it, do not crash
    std::snprintf(err.message, sizeof err.message, "create threw across the plugin boundary");
    rc = 1;
  }
  if (rc != 0) {
    err.message[sizeof err.message - 1] = '\0';
    self_ = nullptr;
    throw PluginError("model '" + label() + "' (" + model_.library_path + "): " +
                      (err.message[0] ? err.message : "create failed without a message"));
  }
}

ModelInstance::~ModelInstance() {
  if (self_) model_.desc->destroy(self_);
}

std::string ModelInstance::label() const {
  return std::string(model_.desc->name) + "@" + model_.desc->version;
}

namespace {
[[noreturn]] void throw_call_error(std::string_view who, const ModelInstance &m, std::int64_t step,
                                   const wb_error &err) {
  std::string msg(who);
  msg += " model " + m.label() + " reported an error";
  if (step >= 0) msg += " at step " + std::to_string(step);
  throw PluginError(msg + ": " + err.message);
}
}  // namespace

void ModelInstance::compute_pairs(wb_pair_batch &b, std::string_view who, std::int64_t step) const {
  wb_error err{};
  if (model_.desc->compute_pairs(self_, &b, &err) != 0) throw_call_error(who, *this, step, err);
}

void ModelInstance::compute_particles(wb_particle_batch &b, std::string_view who, std::int64_t step) const {
  wb_error err{};
  if (model_.desc->compute_particles(self_, &b, &err) != 0) throw_call_error(who, *this, step, err);
}

const char *ModelInstance::analyze(const wb_state_view &v, std::string_view who, std::int64_t step) const {
  const char *obs = nullptr;
  wb_error err{};
  if (model_.desc->analyze(self_, &v, &obs, &err) != 0) throw_call_error(who, *this, step, err);
  return obs;
}

}  // namespace wetbed
