// A self-contained mutation fuzzer for builds without libFuzzer (GCC): deterministic from
// its seed, it takes the valid checkpoints of a corpus folder and feeds mutated copies to
// LLVMFuzzerTestOneInput (fuzz_checkpoint.cpp), which sets the CRC right, so that every
// mutation reaches the contents. Mutations: bit flips, bytes set, the file truncated, and,
// on the decoded sections: a u64 or u32 that reads like a count (or any 8 or 4 bytes) set
// to 0, +-1 of itself, twice itself, 2^32, 2^63 or all ones; a double set to NaN, inf,
// -1 or 1e308; a section cut short, lengthened, dropped or repeated; a number, string or
// key of the meta JSON changed. A crash, an uncaught exception or (in a sanitizer build)
// a finding ends the process and fails the test; with --save-last FILE each input is
// written there first, so the one that crashed can be replayed.
//
//   mutate_checkpoint CORPUS_DIR ITERATIONS SEED [--save-last FILE]
#include <wetbed/kernel/checkpoint.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size);

namespace {

namespace ckpt = wetbed::ckpt;
using nlohmann::json;

struct Mutator {
  std::mt19937_64 rng;
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : rng() % n; }

  std::uint64_t special64(std::uint64_t was) {
    const std::uint64_t v[] = {
        0,          1,          was + 1, was - 1, was * 2,          was / 2,      1ULL << 32,
        1ULL << 40, 1ULL << 63, ~0ULL,   100000,  (1ULL << 32) - 1, 0x7FFFFFFFULL};
    return v[below(sizeof v / sizeof v[0])];
  }
  std::uint32_t special32(std::uint32_t was) {
    const std::uint32_t v[] = {0,           1,           was + 1, was - 1, was * 2,
                               0x7FFFFFFFu, 0x80000000u, ~0u,     100000u, 65536u};
    return v[below(sizeof v / sizeof v[0])];
  }
  double special_double() {
    const double v[] = {std::nan(""), HUGE_VAL, -HUGE_VAL, -1.0, 0.0, 1e308, -1e308, 1e-320, 1e30};
    return v[below(sizeof v / sizeof v[0])];
  }

  // an offset in `s` where a u64 (u32) reads like a count of the section: 1..size
  template <class T>
  std::size_t count_like(const std::string &s) {
    std::vector<std::size_t> at;
    for (std::size_t k = 0; k + sizeof(T) <= s.size(); ++k) {
      T v;
      std::memcpy(&v, s.data() + k, sizeof v);
      if (v >= 1 && v <= s.size()) at.push_back(k);
    }
    if (at.empty()) return s.size() < sizeof(T) ? std::string::npos : below(s.size() - sizeof(T) + 1);
    return at[below(at.size())];
  }

  void mutate_section(std::string &s) {
    switch (below(7)) {
      case 0: {  // a count-like u64
        const std::size_t k = below(3) ? count_like<std::uint64_t>(s) : count_like<std::uint8_t>(s);
        if (k == std::string::npos || k + 8 > s.size()) return;
        std::uint64_t v;
        std::memcpy(&v, s.data() + k, 8);
        v = special64(v);
        std::memcpy(s.data() + k, &v, 8);
        return;
      }
      case 1: {  // a count-like u32 (or i32)
        const std::size_t k = count_like<std::uint32_t>(s);
        if (k == std::string::npos || k + 4 > s.size()) return;
        std::uint32_t v;
        std::memcpy(&v, s.data() + k, 4);
        v = special32(v);
        std::memcpy(s.data() + k, &v, 4);
        return;
      }
      case 2: {  // a double anywhere
        if (s.size() < 8) return;
        const double d = special_double();
        std::memcpy(s.data() + below(s.size() - 7), &d, 8);
        return;
      }
      case 3:  // cut short
        s.resize(below(s.size() + 1));
        return;
      case 4:  // lengthened
        s.append(static_cast<std::size_t>(1 + below(16)), static_cast<char>(below(256)));
        return;
      case 5:  // a byte
        if (!s.empty()) s[below(s.size())] = static_cast<char>(below(256));
        return;
      default:  // a bit
        if (!s.empty()) s[below(s.size())] ^= static_cast<char>(1u << below(8));
        return;
    }
  }

  // a random leaf (or key) of the meta JSON changed
  void mutate_json(json &j) {
    std::vector<json *> nodes;
    std::vector<json *> stack{&j};
    while (!stack.empty()) {
      json *n = stack.back();
      stack.pop_back();
      nodes.push_back(n);
      if (n->is_structured())
        for (auto &e : *n) stack.push_back(&e);
    }
    json &n = *nodes[below(nodes.size())];
    const json values[] = {100000,
                           -1,
                           0,
                           1e300,
                           -1e300,
                           1.5,
                           std::uint64_t(1) << 63,
                           ~std::uint64_t(0),
                           "",
                           "..",
                           "/etc/passwd",
                           "x",
                           nullptr,
                           true,
                           json::array(),
                           json::object()};
    if (n.is_object() && !n.empty() && below(3) == 0) {
      auto it = n.begin();
      std::advance(it, static_cast<long>(below(n.size())));
      n.erase(it.key());
      return;
    }
    if (n.is_object() && below(3) == 0) {
      n["../escape"] = 7;
      return;
    }
    n = values[below(sizeof values / sizeof values[0])];
  }

  std::string mutate(const std::string &file) {
    std::string out = file;
    const int how = static_cast<int>(below(10));
    if (how == 0) {  // raw bytes (the CRC is fixed by the target)
      const int n = 1 + static_cast<int>(below(4));
      for (int k = 0; k < n && !out.empty(); ++k) {
        if (below(2))
          out[below(out.size())] ^= static_cast<char>(1u << below(8));
        else
          out[below(out.size())] = static_cast<char>(below(256));
      }
      return out;
    }
    if (how == 1) {  // truncated
      out.resize(below(out.size() + 1));
      return out;
    }
    ckpt::Sections s;
    try {
      s = ckpt::decode(file);
    } catch (const ckpt::CheckpointError &) {
      return out;
    }
    if (s.items.empty()) return out;
    const int rounds = 1 + static_cast<int>(below(3));
    for (int r = 0; r < rounds; ++r) {
      auto &[name, bytes] = s.items[below(s.items.size())];
      const int what = static_cast<int>(below(12));
      if (name == "meta" && what < 6) {
        json meta = json::parse(bytes, nullptr, false);
        if (meta.is_discarded()) continue;
        mutate_json(meta);
        bytes = meta.dump();
      } else if (what == 11 && s.items.size() > 1) {
        if (below(2))
          s.items.erase(s.items.begin() + static_cast<long>(below(s.items.size())));
        else
          s.items.push_back(s.items[below(s.items.size())]);
      } else {
        mutate_section(bytes);
      }
    }
    return ckpt::encode(s);
  }
};

std::string read_file(const std::filesystem::path &p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char **argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR ITERATIONS SEED [--save-last FILE]\n", argv[0]);
    return 2;
  }
  const std::uint64_t iterations = std::strtoull(argv[2], nullptr, 10);
  const std::uint64_t seed = std::strtoull(argv[3], nullptr, 10);
  const std::string save_last = argc >= 6 && std::string(argv[4]) == "--save-last" ? argv[5] : "";
  std::vector<std::filesystem::path> files;
  for (const auto &e : std::filesystem::recursive_directory_iterator(argv[1]))
    if (e.is_regular_file() && e.path().extension() == ".wbck") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "no .wbck files in %s\n", argv[1]);
    return 2;
  }
  std::vector<std::string> corpus;
  for (const auto &f : files) corpus.push_back(read_file(f));
  // each valid checkpoint once as it is: the path through load_state and the steps
  for (const auto &c : corpus)
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t *>(c.data()), c.size());
  Mutator m{std::mt19937_64(seed)};
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t it = 0; it < iterations; ++it) {
    const std::string input = m.mutate(corpus[m.below(corpus.size())]);
    if (!save_last.empty()) std::ofstream(save_last, std::ios::binary | std::ios::trunc) << input;
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t *>(input.data()), input.size());
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%llu mutated checkpoints from %zu corpus files (seed %llu) in %.1f s: no crash\n",
              static_cast<unsigned long long>(iterations), corpus.size(),
              static_cast<unsigned long long>(seed), s);
  return 0;
}
