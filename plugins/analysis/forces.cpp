// forces: time-averaged magnitudes of the forces on the particles by origin (contact,
// liquid bridge, drag, pressure gradient, gravity) — overall, per cell and binned by
// the local solids fraction (Tang et al. 2017 Fig. 11, Tables 4-5).
#include "gas_fields.hpp"
#include "particle_fields.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Magnitudes |F| of the force on each particle by origin, from the last force "
    "evaluation: contact (normal + tangential + rolling stages), cohesion (liquid bridge: "
    "capillary + lubrication), drag, pressure_gradient (-V_p grad p), gravity (m |g|); a "
    "force the scene does not have (no liquid, no gas) is 0. Declares the force split of "
    "the state view (filled only on the steps this model samples). Time series FILE "
    "(default forces.csv): t [s] and the mean magnitude over the particles of each force "
    "[N]. From the samples with t >= average_start: per cell of a grid (cells; null: the "
    "gas grid, or one cell without gas) the mean magnitude over every particle-sample "
    "whose centre is in the cell, CELLS_FILE (default forces_cells.csv): ix, iy, iz, x "
    "[m], y [m], z [m] (cell centre), particle_samples [1], then the five forces [N]; "
    "binned by the particle's solids fraction phi (1 - the gas fraction at the particle "
    "with gas; else the cell's sum of particle volumes with centre inside over its "
    "volume), BINS_FILE (default forces_solids_fraction.csv): phi_lo [1], phi_hi [1], "
    "particle_samples [1], the five forces [N]; solids_fraction_bins equal bins over [0, "
    "solids_fraction_max], the last also taking phi above. Both written at the end. "
    "Observables: the time-averaged mean magnitude of each force, each over gravity "
    "(<name>_over_gravity), particle_samples.";

const wb_param kParams[] = {
    wb::sdk::text("file", "\"forces.csv\"", "Time-series CSV below the output folder."),
    wb::sdk::text("cells_file", "\"forces_cells.csv\"", "Per-cell CSV (written at the end)."),
    wb::sdk::text("bins_file", "\"forces_solids_fraction.csv\"",
                  "Solids-fraction bins CSV (written at the end)."),
    wb::sdk::integer_list("cells", 1, 1e6, "null",
                          "[nx, ny, nz] cells over the domain for the per-cell averages; null: the gas "
                          "grid (one cell without gas)."),
    wb::sdk::integer("solids_fraction_bins", "1", 1, 1000, "13", "Number of solids-fraction bins."),
    wb::sdk::number("solids_fraction_max", "1", 0, 1, "0.65",
                    "Upper end of the bins (the last bin takes phi above)", true),
    average_start_param(),
};

constexpr size_t kForces = 5;
const char *const kNames[kForces] = {"contact", "cohesion", "drag", "pressure_gradient", "gravity"};

double mag(const double *x, const double *y, const double *z, size_t k) {
  return x ? std::sqrt(x[k] * x[k] + y[k] * y[k] + z[k] * z[k]) : 0.0;
}

class Forces {
 public:
  Forces(const wb::sdk::Params &p, const wb_host *host)
      : host_(host),
        file_(p.text("file")),
        cells_file_(p.text("cells_file")),
        bins_file_(p.text("bins_file")),
        bins_(static_cast<size_t>(p.integer("solids_fraction_bins"))),
        phi_max_(p.number("solids_fraction_max")),
        start_(p.number("average_start")) {
    check_relative("forces", "file", file_);
    check_relative("forces", "cells_file", cells_file_);
    check_relative("forces", "bins_file", bins_file_);
    if (p.has("cells")) cells_ = cells_param("forces", p);
    bin_sum_.assign(bins_ * kForces, 0.0);
    bin_count_.assign(bins_, 0.0);
  }

  const char *analyze(const wb_state_view &v) {
    if (called_ && v.step == last_step_) {
      if (v.final_call) finish();
      return observables_.c_str();
    }
    const char *m = "forces";
    need(m, "x", v.x, v.n), need(m, "y", v.y, v.n), need(m, "z", v.z, v.n);
    need(m, "mass", v.mass, v.n), need(m, "radius", v.radius, v.n);
    need(m, "contact_fx", v.contact_fx, v.n);
    if (v.has_gas)
      need(m, "drag_fx", v.drag_fx, v.n), need(m, "pgrad_fx", v.pgrad_fx, v.n),
          need(m, "particle_eps", v.particle_eps, v.n);
    if (!called_) setup(v);

    const double g =
        std::sqrt(v.gravity[0] * v.gravity[0] + v.gravity[1] * v.gravity[1] + v.gravity[2] * v.gravity[2]);
    // solids fraction per sample cell (used without gas)
    std::vector<double> cell_phi;
    if (!v.has_gas) {
      cell_phi.assign(grid_.size(), 0.0);
      for (size_t k = 0; k < v.n; ++k) {
        const size_t c = grid_.cell(v.x[k], v.y[k], v.z[k]);
        if (c != SampleGrid::kOutside) cell_phi[c] += sphere_volume(v.radius[k]) / grid_.cell_volume();
      }
    }
    std::array<double, kForces> mean{};
    const bool averaging = v.time >= start_;
    for (size_t k = 0; k < v.n; ++k) {
      const std::array<double, kForces> f = {mag(v.contact_fx, v.contact_fy, v.contact_fz, k),
                                             mag(v.cohesion_fx, v.cohesion_fy, v.cohesion_fz, k),
                                             v.has_gas ? mag(v.drag_fx, v.drag_fy, v.drag_fz, k) : 0.0,
                                             v.has_gas ? mag(v.pgrad_fx, v.pgrad_fy, v.pgrad_fz, k) : 0.0,
                                             v.mass[k] * g};
      for (size_t i = 0; i < kForces; ++i) mean[i] += f[i];
      if (!averaging) continue;
      const size_t c = grid_.cell(v.x[k], v.y[k], v.z[k]);
      if (c == SampleGrid::kOutside) continue;
      double phi = v.has_gas ? 1 - v.particle_eps[k] : cell_phi[c];
      if (!(phi >= 0)) phi = 0;  // (NaN would make the bin index undefined)
      size_t b =
          phi >= phi_max_ ? bins_ - 1 : static_cast<size_t>(phi / phi_max_ * static_cast<double>(bins_));
      if (b >= bins_) b = bins_ - 1;
      for (size_t i = 0; i < kForces; ++i) {
        cell_sum_[c * kForces + i] += f[i];
        bin_sum_[b * kForces + i] += f[i];
        total_sum_[i] += f[i];
      }
      cell_count_[c] += 1, bin_count_[b] += 1, total_count_ += 1;
    }
    std::string row =
        called_ ? "" : "t [s],contact [N],cohesion [N],drag [N],pressure_gradient [N],gravity [N]\n";
    const double inv = v.n ? 1.0 / static_cast<double>(v.n) : 0.0;
    row += csv_row({v.time, mean[0] * inv, mean[1] * inv, mean[2] * inv, mean[3] * inv, mean[4] * inv});
    wb::sdk::Host(host_).append_file(file_, row);
    called_ = true;
    last_step_ = v.step;
    if (v.final_call) finish();
    observables_ = observables();
    return observables_.c_str();
  }

  std::string save_state() {
    StateOut s("forces/1");
    s.u64(called_), s.u64(last_step_), s.f64(total_count_);
    for (size_t i = 0; i < kForces; ++i) s.f64(total_sum_[i]);
    for (size_t d = 0; d < 3; ++d) s.u64(grid_.n[d]), s.f64(grid_.lo[d]), s.f64(grid_.dx[d]);
    s.vec(cell_sum_), s.vec(cell_count_), s.vec(bin_sum_), s.vec(bin_count_);
    return s.take();
  }
  void load_state(const std::string &data) {
    StateIn s(data, "forces/1");
    called_ = s.u64() != 0, last_step_ = s.u64(), total_count_ = s.f64();
    for (size_t i = 0; i < kForces; ++i) total_sum_[i] = s.f64();
    for (size_t d = 0; d < 3; ++d)
      grid_.n[d] = static_cast<size_t>(s.u64()), grid_.lo[d] = s.f64(), grid_.dx[d] = s.f64();
    const size_t nc = called_ ? grid_.size() : 0;
    s.vec(cell_sum_, nc * kForces, "per-cell sums"), s.vec(cell_count_, nc, "per-cell counts");
    s.vec(bin_sum_, bins_ * kForces, "bin sums"), s.vec(bin_count_, bins_, "bin counts");
    s.done();
  }
  std::string wb_state_buffer_;

 private:
  void setup(const wb_state_view &v) {
    if (cells_) {
      grid_ = SampleGrid(*cells_, v.domain_lo, v.domain_hi);
    } else if (v.has_gas) {
      const GasGrid g = need_gas("forces", v);
      for (size_t d = 0; d < 3; ++d) grid_.n[d] = g.n[d], grid_.lo[d] = g.lo[d], grid_.dx[d] = g.dx[d];
    } else {
      grid_ = SampleGrid({1, 1, 1}, v.domain_lo, v.domain_hi);
    }
    cell_sum_.assign(grid_.size() * kForces, 0.0);
    cell_count_.assign(grid_.size(), 0.0);
  }

  void finish() {
    std::string header;
    for (const char *n : kNames) header += std::string(",") + n + " [N]";
    std::string cells = "ix [1],iy [1],iz [1],x [m],y [m],z [m],particle_samples [1]" + header + "\n";
    for (size_t iz = 0; iz < grid_.n[2]; ++iz)
      for (size_t iy = 0; iy < grid_.n[1]; ++iy)
        for (size_t ix = 0; ix < grid_.n[0]; ++ix) {
          const size_t c = ix + grid_.n[0] * (iy + grid_.n[1] * iz);
          const double cnt = cell_count_[c], inv = cnt > 0 ? 1 / cnt : NAN;  // NaN -> empty field
          cells += csv_row({static_cast<double>(ix), static_cast<double>(iy), static_cast<double>(iz),
                            grid_.centre(0, ix), grid_.centre(1, iy), grid_.centre(2, iz), cnt,
                            cell_sum_[c * kForces] * inv, cell_sum_[c * kForces + 1] * inv,
                            cell_sum_[c * kForces + 2] * inv, cell_sum_[c * kForces + 3] * inv,
                            cell_sum_[c * kForces + 4] * inv});
        }
    std::string bins = "phi_lo [1],phi_hi [1],particle_samples [1]" + header + "\n";
    for (size_t b = 0; b < bins_; ++b) {
      const double w = phi_max_ / static_cast<double>(bins_);
      const double cnt = bin_count_[b], inv = cnt > 0 ? 1 / cnt : NAN;
      bins += csv_row({w * static_cast<double>(b), b + 1 == bins_ ? 1.0 : w * static_cast<double>(b + 1), cnt,
                       bin_sum_[b * kForces] * inv, bin_sum_[b * kForces + 1] * inv,
                       bin_sum_[b * kForces + 2] * inv, bin_sum_[b * kForces + 3] * inv,
                       bin_sum_[b * kForces + 4] * inv});
    }
    wb::sdk::Host h(host_);
    h.write_file(cells_file_, cells);
    h.write_file(bins_file_, bins);
  }

  std::string observables() const {
    auto num = [](double x) { return std::isfinite(x) ? fmt_g17(x) : std::string("null"); };
    std::string s = "{\"particle_samples\":" + num(total_count_);
    const double inv = total_count_ > 0 ? 1 / total_count_ : NAN;
    const double grav = total_sum_[kForces - 1] * inv;
    for (size_t i = 0; i < kForces; ++i) {
      s += std::string(",\"") + kNames[i] + "\":" + num(total_sum_[i] * inv);
      if (i + 1 < kForces)
        s += std::string(",\"") + kNames[i] + "_over_gravity\":" + num(total_sum_[i] * inv / grav);
    }
    return s + "}";
  }

  const wb_host *host_;
  std::string file_, cells_file_, bins_file_;
  size_t bins_;
  double phi_max_, start_;
  std::optional<std::array<size_t, 3>> cells_;
  SampleGrid grid_;
  bool called_ = false;
  uint64_t last_step_ = 0;
  std::vector<double> cell_sum_, cell_count_, bin_sum_, bin_count_;
  std::array<double, kForces> total_sum_{};
  double total_count_ = 0;
  std::string observables_;
};

}  // namespace

wb_model_desc forces_model() {
  return wb::sdk::analysis_model<Forces>("forces", "1.0.0", kDoc, kParams, WB_VIEW_FORCE_SPLIT);
}

}  // namespace wb::analysis
