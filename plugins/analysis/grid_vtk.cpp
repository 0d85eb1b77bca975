// grid_vtk: the gas grid with the gas fields and the time-averaged particle fields, as
// VTK XML RectilinearGrid snapshots (.vtr) plus a ParaView collection (.pvd).
#include "gas_fields.hpp"
#include "particle_fields.hpp"
#include "vtk_xml.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Gas-grid snapshots for ParaView: each call writes FOLDER/grid_NNNNNN.vtr (VTK XML "
    "RectilinearGrid, the gas cells, raw appended Float64 cell data) and rewrites "
    "FOLDER/grid.pvd listing every snapshot with its simulated time. Cell data, at the "
    "time of the snapshot: gas_velocity (m/s, 3; cell-centre average of the staggered "
    "faces), pressure (Pa, relative to the outlet), void_fraction (1), particle_velocity "
    "(m/s, 3; mass-weighted mean velocity of the particles whose centre is in the cell, 0 "
    "where none), particle_count; time averages over the samples with t >= average_start "
    "(all zero before the first): void_fraction_mean, gas_velocity_mean (m/s, 3), "
    "pressure_mean (Pa), solids_fraction_mean (1 - void_fraction_mean), "
    "particle_velocity_mean (m/s, 3; sum of m v over sum of m across the samples), "
    "particle_count_mean. Field data: TimeValue (s), average_samples. Observables: "
    "snapshots, average_samples, collection.";

const wb_param kParams[] = {
    wb::sdk::text("folder", "\"grid\"", "Folder below the output folder for the .vtr files and grid.pvd."),
    average_start_param(),
};

struct Snap {
  std::string file;
  double time;
};

class GridVtk {
 public:
  GridVtk(const wb::sdk::Params &p, const wb_host *host)
      : host_(host), folder_(p.text("folder")), start_(p.number("average_start")) {
    while (!folder_.empty() && folder_.back() == '/') folder_.pop_back();
    if (!folder_.empty()) {
      check_relative("grid_vtk", "folder", folder_);
      prefix_ = folder_ + "/";
    }
  }

  const char *analyze(const wb_state_view &v) {
    if (!snaps_.empty() && v.step == last_step_) return observables_.c_str();  // final = last
    const GasGrid g = need_gas("grid_vtk", v);
    const size_t nc = g.size();
    if (sum_eps_.empty()) resize(nc);
    if (sum_eps_.size() != nc)
      throw wb::sdk::Failure("grid_vtk: the gas grid changed size (" + std::to_string(sum_eps_.size()) +
                             " -> " + std::to_string(nc) + " cells)");
    const char *m = "grid_vtk";
    need(m, "x", v.x, v.n), need(m, "y", v.y, v.n), need(m, "z", v.z, v.n), need(m, "mass", v.mass, v.n);
    need(m, "vx", v.vx, v.n), need(m, "vy", v.vy, v.n), need(m, "vz", v.vz, v.n);

    // particle fields of this sample
    std::vector<double> mass(nc, 0.0), mom(3 * nc, 0.0), count(nc, 0.0);
    for (size_t k = 0; k < v.n; ++k) {
      const size_t c = g.cell(v.x[k], v.y[k], v.z[k]);
      if (c == nc) continue;
      mass[c] += v.mass[k];
      mom[3 * c] += v.mass[k] * v.vx[k], mom[3 * c + 1] += v.mass[k] * v.vy[k],
          mom[3 * c + 2] += v.mass[k] * v.vz[k];
      count[c] += 1;
    }
    if (v.time >= start_) {
      ++samples_;
      for (size_t c = 0; c < nc; ++c) {
        sum_eps_[c] += v.gas_eps[c], sum_p_[c] += v.gas_p[c], sum_count_[c] += count[c];
        sum_u_[3 * c] += v.gas_ux[c], sum_u_[3 * c + 1] += v.gas_uy[c], sum_u_[3 * c + 2] += v.gas_uz[c];
        sum_mass_[c] += mass[c];
        for (int d = 0; d < 3; ++d)
          sum_mom_[3 * c + static_cast<size_t>(d)] += mom[3 * c + static_cast<size_t>(d)];
      }
    }
    write_snapshot(v, g, mass, mom, count);
    last_step_ = v.step;
    observables_ = "{\"snapshots\":" + std::to_string(snaps_.size()) +
                   ",\"average_samples\":" + std::to_string(samples_) + ",\"collection\":\"" + prefix_ +
                   "grid.pvd\"}";
    return observables_.c_str();
  }

  std::string save_state() {
    StateOut s("grid_vtk/1");
    s.u64(samples_), s.u64(last_step_), s.u64(snaps_.size());
    for (const Snap &sn : snaps_) s.text(sn.file), s.f64(sn.time);
    s.vec(sum_eps_), s.vec(sum_p_), s.vec(sum_count_), s.vec(sum_mass_), s.vec(sum_u_), s.vec(sum_mom_);
    return s.take();
  }
  void load_state(const std::string &data) {
    StateIn s(data, "grid_vtk/1");
    samples_ = s.u64(), last_step_ = s.u64();
    snaps_.resize(s.count(16, "snapshots"));  // each a file name (its length) and a time
    for (Snap &sn : snaps_) sn.file = s.text(), sn.time = s.f64();
    const size_t nc = s.count(8, "cells");  // the grid's size, from the scene
    resize(nc);
    for (double &x : sum_eps_) x = s.f64();
    s.vec(sum_p_, nc, "pressure sums"), s.vec(sum_count_, nc, "count sums"),
        s.vec(sum_mass_, nc, "mass sums");
    s.vec(sum_u_, 3 * nc, "gas velocity sums"), s.vec(sum_mom_, 3 * nc, "momentum sums");
    s.done();
  }
  std::string wb_state_buffer_;

 private:
  void resize(size_t nc) {
    sum_eps_.assign(nc, 0.0), sum_p_.assign(nc, 0.0), sum_count_.assign(nc, 0.0), sum_mass_.assign(nc, 0.0);
    sum_u_.assign(3 * nc, 0.0), sum_mom_.assign(3 * nc, 0.0);
  }

  void write_snapshot(const wb_state_view &v, const GasGrid &g, const std::vector<double> &mass,
                      const std::vector<double> &mom, const std::vector<double> &count) {
    const size_t nc = g.size();
    const double inv = samples_ ? 1.0 / static_cast<double>(samples_) : 0.0;
    std::vector<double> u(3 * nc), vp(3 * nc), vp_mean(3 * nc), u_mean(3 * nc);
    std::vector<double> eps(v.gas_eps, v.gas_eps + nc), p(v.gas_p, v.gas_p + nc);
    std::vector<double> eps_mean(nc), p_mean(nc), phi_mean(nc), count_mean(nc);
    for (size_t c = 0; c < nc; ++c) {
      u[3 * c] = v.gas_ux[c], u[3 * c + 1] = v.gas_uy[c], u[3 * c + 2] = v.gas_uz[c];
      eps_mean[c] = sum_eps_[c] * inv, p_mean[c] = sum_p_[c] * inv, count_mean[c] = sum_count_[c] * inv;
      phi_mean[c] = samples_ ? 1 - eps_mean[c] : 0.0;
      for (size_t d = 0; d < 3; ++d) {
        vp[3 * c + d] = mass[c] > 0 ? mom[3 * c + d] / mass[c] : 0.0;
        vp_mean[3 * c + d] = sum_mass_[c] > 0 ? sum_mom_[3 * c + d] / sum_mass_[c] : 0.0;
        u_mean[3 * c + d] = sum_u_[3 * c + d] * inv;
      }
    }
    SampleGrid sg;
    for (size_t d = 0; d < 3; ++d) sg.n[d] = g.n[d], sg.lo[d] = g.lo[d], sg.dx[d] = g.dx[d];
    const std::string vtr = rectilinear_grid(sg, v.time,
                                             {{"gas_velocity", 3, &u},
                                              {"pressure", 1, &p},
                                              {"void_fraction", 1, &eps},
                                              {"particle_velocity", 3, &vp},
                                              {"particle_count", 1, &count},
                                              {"void_fraction_mean", 1, &eps_mean},
                                              {"gas_velocity_mean", 3, &u_mean},
                                              {"pressure_mean", 1, &p_mean},
                                              {"solids_fraction_mean", 1, &phi_mean},
                                              {"particle_velocity_mean", 3, &vp_mean},
                                              {"particle_count_mean", 1, &count_mean}});
    char name[64];
    std::snprintf(name, sizeof name, "grid_%06zu.vtr", snaps_.size());
    wb::sdk::Host h(host_);
    h.write_file(prefix_ + name, vtr);
    snaps_.push_back({name, v.time});
    std::string pvd = std::string(
                          "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
                          "byte_order=\"") +
                      kByteOrder + "\" header_type=\"UInt64\">\n  <Collection>\n";
    for (const Snap &sn : snaps_)
      pvd += "    <DataSet timestep=\"" + fmt_g17(sn.time) + "\" group=\"\" part=\"0\" file=\"" + sn.file +
             "\"/>\n";
    pvd += "  </Collection>\n</VTKFile>\n";
    h.write_file(prefix_ + "grid.pvd", pvd);
  }

  const wb_host *host_;
  std::string folder_, prefix_;
  double start_;
  uint64_t samples_ = 0, last_step_ = 0;
  std::vector<Snap> snaps_;
  std::vector<double> sum_eps_, sum_p_, sum_count_, sum_mass_, sum_u_, sum_mom_;
  std::string observables_;
};

}  // namespace

wb_model_desc grid_vtk_model() {
  return wb::sdk::analysis_model<GridVtk>("grid_vtk", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
