// Shared parts of the particle-based diagnostics (see particle_fields.hpp).
#include "particle_fields.hpp"

#include "vtk_xml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wb::analysis {

SampleGrid::SampleGrid(const std::array<size_t, 3> &cells, const double *dom_lo, const double *dom_hi)
    : n(cells) {
  for (int d = 0; d < 3; ++d) {
    lo[d] = dom_lo[d];
    const double len = dom_hi[d] - dom_lo[d];
    if (!(len > 0))
      throw wb::sdk::Failure("sampling grid: the domain has no extent along axis " + std::to_string(d) +
                             " (lo = " + fmt_g17(dom_lo[d]) + ", hi = " + fmt_g17(dom_hi[d]) + ")");
    dx[d] = len / static_cast<double>(n[d]);
  }
}

size_t SampleGrid::layer(double z) const {
  const double f = (z - lo[2]) / dx[2];
  if (!(f >= 0) || f > static_cast<double>(n[2])) return kOutside;
  return std::min(static_cast<size_t>(f), n[2] - 1);
}

std::array<size_t, 3> cells_param(const char *model, const wb::sdk::Params &p, const char *name) {
  const auto &j = p.at(name);
  if (!j.is_array() || j.size() != 3)
    throw wb::sdk::Failure(std::string(model) + ": parameter '" + name +
                           "' must list three cell counts [nx, ny, nz], got " + j.dump());
  std::array<size_t, 3> n{};
  for (size_t d = 0; d < 3; ++d) {
    const long long v = j[d].get<long long>();
    if (v < 1)
      throw wb::sdk::Failure(std::string(model) + ": parameter '" + name + "' = " + j.dump() +
                             ": every count must be >= 1");
    n[d] = static_cast<size_t>(v);
  }
  return n;
}

std::vector<double> numbers_param(const char *model, const wb::sdk::Params &p, const char *name) {
  const auto &j = p.at(name);
  if (!j.is_array() || j.empty())
    throw wb::sdk::Failure(std::string(model) + ": parameter '" + name +
                           "' must list at least one value, got " + j.dump());
  std::vector<double> out;
  for (const auto &x : j) out.push_back(x.get<double>());
  return out;
}

size_t layers_for(const wb_state_view &v, double dz) {
  const double h = v.domain_hi[2] - v.domain_lo[2];
  return std::max<size_t>(1, static_cast<size_t>(std::llround(h / dz)));
}

std::vector<double> solids_profile(const wb_state_view &v, size_t layers) {
  const std::array<size_t, 3> one{1, 1, layers};
  const SampleGrid g(one, v.domain_lo, v.domain_hi);
  std::vector<double> phi(layers, 0.0);
  for (size_t k = 0; k < v.n; ++k) {
    const size_t c = g.cell(v.x[k], v.y[k], v.z[k]);
    if (c != SampleGrid::kOutside) phi[c] += sphere_volume(v.radius[k]);
  }
  const double inv = 1.0 / g.cell_volume();
  for (double &p : phi) p *= inv;
  return phi;
}

double bed_height_of(const std::vector<double> &phi, double lo, double dz, double threshold) {
  for (size_t k = phi.size(); k-- > 0;) {
    if (phi[k] < threshold) continue;
    if (k + 1 == phi.size()) return lo + dz * static_cast<double>(phi.size());
    const double zk = lo + (static_cast<double>(k) + 0.5) * dz;
    return zk + dz * (phi[k] - threshold) / (phi[k] - phi[k + 1]);
  }
  return 0.0;
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt_g17(v) : std::string(); }

std::string csv_row(std::initializer_list<double> values) {
  std::string row;
  bool first = true;
  for (double v : values) {
    if (!first) row += ',';
    row += csv_number(v);
    first = false;
  }
  return row + '\n';
}

wb_param average_start_param() {
  return wb::sdk::number("average_start", "s", 0, HUGE_VAL, "0",
                         "Samples taken at t >= average_start enter the time averages (the "
                         "start-up transient before it is left out); the host's 'start' and "
                         "'every' decide when samples are taken.");
}

StateIn::StateIn(const std::string &data, const char *tag) : s_(data), tag_(tag) {
  const std::string got = text();
  if (got != tag_)
    throw wb::sdk::Failure(std::string("checkpoint state is '") + got.substr(0, 64) + "', expected '" + tag_ +
                           "'");
}

void StateIn::raw(void *p, size_t bytes) {
  if (bytes > s_.size() - pos_)
    throw wb::sdk::Failure(tag_ + ": checkpoint state is truncated (" + std::to_string(s_.size()) +
                           " bytes)");
  if (bytes) std::memcpy(p, s_.data() + pos_, bytes);
  pos_ += bytes;
}

std::string StateIn::text() {
  const uint64_t len = u64();
  if (len > s_.size() - pos_)
    throw wb::sdk::Failure(tag_ + ": checkpoint state is truncated (" + std::to_string(s_.size()) +
                           " bytes)");
  std::string out = s_.substr(pos_, len);
  pos_ += len;
  return out;
}

size_t StateIn::count(size_t bytes_each, const char *what) {
  const uint64_t n = u64();
  if (n > (s_.size() - pos_) / bytes_each)
    throw wb::sdk::Failure(tag_ + ": checkpoint state claims " + std::to_string(n) + " " + what +
                           ", more than its " + std::to_string(s_.size() - pos_) + " bytes left hold");
  return static_cast<size_t>(n);
}

void StateIn::check_length(uint64_t len, size_t expect, const char *what) const {
  if (len != expect)
    throw wb::sdk::Failure(tag_ + ": checkpoint holds " + std::to_string(len) + " " + what +
                           " values, this instance has " + std::to_string(expect) +
                           " (were the parameters changed?)");
}

void StateIn::vec(std::vector<double> &v, size_t expect, const char *what) {
  check_length(u64(), expect, what);
  v.resize(expect);
  raw(v.data(), v.size() * sizeof(double));
}

void StateIn::vec(std::vector<uint64_t> &v, size_t expect, const char *what) {
  check_length(u64(), expect, what);
  v.resize(expect);
  raw(v.data(), v.size() * sizeof(uint64_t));
}

void StateIn::done() const {
  if (pos_ != s_.size())
    throw wb::sdk::Failure(tag_ + ": checkpoint state has " + std::to_string(s_.size() - pos_) +
                           " bytes left over");
}

std::string rectilinear_grid(const SampleGrid &g, double time, const std::vector<CellArray> &arrays) {
  AppendedBlock b;
  const std::string extent =
      "0 " + std::to_string(g.n[0]) + " 0 " + std::to_string(g.n[1]) + " 0 " + std::to_string(g.n[2]);
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += std::string("<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"") + kByteOrder +
       "\" header_type=\"UInt64\">\n";
  x += "  <RectilinearGrid WholeExtent=\"" + extent + "\">\n";
  x += "    <FieldData>\n      ";
  x += b.array("Float64", "TimeValue", 1, &time, sizeof time, " NumberOfTuples=\"1\"");
  x += "    </FieldData>\n";
  x += "    <Piece Extent=\"" + extent + "\">\n";
  x += "      <CellData>\n";
  for (const CellArray &a : arrays) {
    const size_t want = g.size() * static_cast<size_t>(a.components);
    if (a.data->size() != want)
      throw wb::sdk::Failure(std::string("vtr: array '") + a.name + "' has " +
                             std::to_string(a.data->size()) + " values, expected " + std::to_string(want));
    x += "        " +
         b.array("Float64", a.name, a.components, a.data->data(), a.data->size() * sizeof(double));
  }
  x += "      </CellData>\n";
  x += "      <Coordinates>\n";
  const char *names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    std::vector<double> c(g.n[static_cast<size_t>(d)] + 1);
    for (size_t i = 0; i < c.size(); ++i)
      c[i] = g.lo[static_cast<size_t>(d)] + static_cast<double>(i) * g.dx[static_cast<size_t>(d)];
    x += "        " + b.array("Float64", names[d], 1, c.data(), c.size() * sizeof(double));
  }
  x += "      </Coordinates>\n";
  x += "    </Piece>\n";
  x += "  </RectilinearGrid>\n";
  x += b.element();
  x += "</VTKFile>\n";
  return x;
}

}  // namespace wb::analysis
