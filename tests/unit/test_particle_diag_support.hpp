// Shared by the tests of the particle-based diagnostics (test_analysis_flow.cpp,
// test_analysis_bed.cpp): a CSV reader for `name [unit]` headers, ModelRun with the
// checkpoint hooks, and a python runner for the tools.
#pragma once

#include "test_analysis_support.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace diag_test {

using namespace analysis_test;

// A CSV with a header row: columns by name, empty fields read as NaN.
struct Csv {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> col;
  size_t rows = 0;

  explicit Csv(const fs::path &p) {
    if (!fs::exists(p)) throw std::runtime_error(p.string() + ": no such file");
    const auto ls = lines(slurp(p));
    if (ls.empty()) throw std::runtime_error(p.string() + ": empty");
    header = split(ls[0]);
    for (size_t r = 1; r < ls.size(); ++r) {
      const auto cells = split(ls[r]);
      if (cells.size() != header.size())
        throw std::runtime_error(p.string() + ": row " + std::to_string(r) + " has " +
                                 std::to_string(cells.size()) + " fields");
      for (size_t c = 0; c < cells.size(); ++c)
        col[header[c]].push_back(cells[c].empty() ? NAN : std::stod(cells[c]));
      ++rows;
    }
  }
  const std::vector<double> &operator[](const std::string &name) const {
    auto it = col.find(name);
    if (it == col.end()) throw std::runtime_error("no column '" + name + "'");
    return it->second;
  }
};

// ModelRun (test_analysis_support.hpp) with the final call and the checkpoint hooks.
class Diag : public ModelRun {
 public:
  Diag(const std::string &model, nlohmann::json params, const std::string &tag = "a")
      : ModelRun(model, std::move(params), "_" + tag) {}
  // the final call, then the files are published
  nlohmann::json finish(wb_state_view v) {
    v.final_call = 1;
    auto obs = analyze(v);
    out().flush();
    return obs;
  }
  std::string state() {
    const void *data = nullptr;
    size_t size = 0;
    wb_error err{};
    const wetbed::ModelInstance &m = instance();
    if (!m.desc().get_state) throw std::runtime_error("model has no get_state");
    if (m.desc().get_state(m.self(), &data, &size, &err) != 0) throw std::runtime_error(err.message);
    return std::string(static_cast<const char *>(data), size);
  }
  std::string restore(const std::string &s) {
    wb_error err{};
    const wetbed::ModelInstance &m = instance();
    return m.desc().set_state(m.self(), s.data(), s.size(), &err) != 0 ? err.message : "";
  }
};

// Sets every particle's radius and mass (density rho) to the same values.
inline void uniform_spheres(State &s, double r, double rho) {
  for (size_t k = 0; k < s.id.size(); ++k) {
    s.radius[k] = r;
    s.mass[k] = rho * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
    s.inertia[k] = 0.4 * s.mass[k] * r * r;
  }
}

inline void set_domain(State &s, std::array<double, 3> lo, std::array<double, 3> hi) {
  for (int d = 0; d < 3; ++d)
    s.v.domain_lo[d] = lo[static_cast<size_t>(d)], s.v.domain_hi[d] = hi[static_cast<size_t>(d)];
}

inline std::string system_python() {
  if (const char *p = std::getenv("WETBED_PYTHON"); p && *p) return p;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

inline std::pair<int, std::string> run_command(const std::string &cmd) {
  std::string out;
  FILE *p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, ""};
  char buf[4096];
  for (size_t r; (r = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, r);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace diag_test
