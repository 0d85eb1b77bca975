// mass_flux: time-averaged particle mass flux eps_s rho_p v_bar per cell and as lateral
// profiles at chosen heights (Tang et al. 2017, Eq. 25 of Sec. 3.4.3; Fig. 15, 16, 21, 22).
#include "time_average.hpp"

#include <algorithm>
#include <cmath>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Time-averaged particle mass flux phi_i = eps_s rho_p v_bar_i per cell (Tang et al. "
    "2017, Sec. 3.4.3) on a grid of cells [nx, ny, nz] over the domain box. In one sample "
    "and one cell, eps_s = sum of particle volumes (4/3) pi r^3 whose centre is in the cell "
    "/ cell volume V_c (centre binning), rho_p the cell's particle density (sum m / sum of "
    "volumes) and v_bar the mass-weighted mean particle velocity, so that eps_s rho_p v_bar "
    "= sum_k m_k v_k / V_c exactly, also for mixed sizes and densities. The time average "
    "is the mean of that over the samples taken at t >= average_start, empty samples "
    "counting as zero flux. Outputs at the end: mass_flux_cells.csv, header 'x [m],y [m],"
    "z [m],eps_s [1],flux_x [kg/(m^2 s)],flux_y [kg/(m^2 s)],flux_z [kg/(m^2 s)]' (cell "
    "centres, x fastest), and mass_flux_profile.csv, header 'height [m],x [m],flux_x "
    "[kg/(m^2 s)],flux_z [kg/(m^2 s)],eps_s [1]': for each height the cell layer that "
    "holds it, depth-averaged (mean over the ny cells). flux_z is the axial (vertical) "
    "flux, flux_x the lateral one. The final call takes no sample. Observables: samples and "
    "per height the solids mass flows through that layer's cross-section (kg/s): up_flow = "
    "sum over the layer's cells of max(flux_z, 0) dx dy, down_flow = sum of min(flux_z, 0) "
    "dx dy (negative) and net_flow = their sum (near zero in a steady bed). Accumulators "
    "are saved in checkpoints.";

const wb_param kParams[] = {
    wb::sdk::integer_list("cells", 1, 1e6, "[30, 1, 100]",
                          "Cells [nx, ny, nz] over the domain box (default: 5 mm cells across "
                          "Tang's 0.15 x 0.02 x 0.5 m single-spout bed, one cell in depth)."),
    wb::sdk::number_list("heights", "m", -HUGE_VAL, HUGE_VAL, "[0.02, 0.05, 0.10, 0.15]",
                         "Heights z of the lateral profiles (Tang Fig. 15/16: 20, 50, 100 "
                         "and 150 mm)."),
    average_start_param(),
};

// time sums per cell: particle volume, m vx, m vy, m vz
class MassFlux : public TimeAverage {
 public:
  MassFlux(const wb::sdk::Params &p, const wb_host *host) : MassFlux(p, host, cells_param("mass_flux", p)) {}

  const char *analyze(const wb_state_view &v) {
    const SampleGrid g(cells_, v.domain_lo, v.domain_hi);
    if (!v.final_call && in_window(v)) sample(v, g);
    if (v.final_call) write(g);
    return publish(observables(g));
  }

  std::string save_state() const {
    StateOut o(kTag);
    save_samples(o);
    save_sums(o);
    return o.take();
  }
  void load_state(const std::string &s) {
    StateIn in(s, kTag);
    load_samples(in);
    load_sums(in, "accumulator");
    in.done();
  }

 private:
  static constexpr const char *kTag = "mass_flux/1";
  static constexpr size_t kSlots = 4;

  MassFlux(const wb::sdk::Params &p, const wb_host *host, const std::array<size_t, 3> &cells)
      : TimeAverage(p, host, cells[0] * cells[1] * cells[2], kSlots),
        cells_(cells),
        heights_(numbers_param("mass_flux", p, "heights")) {}

  void sample(const wb_state_view &v, const SampleGrid &g) {
    const char *m = "mass_flux";
    need(m, "x", v.x, v.n), need(m, "y", v.y, v.n), need(m, "z", v.z, v.n);
    need(m, "vx", v.vx, v.n), need(m, "vy", v.vy, v.n), need(m, "vz", v.vz, v.n);
    need(m, "mass", v.mass, v.n), need(m, "radius", v.radius, v.n);
    for (size_t k = 0; k < v.n; ++k) {
      const size_t c = g.cell(v.x[k], v.y[k], v.z[k]);
      if (c == SampleGrid::kOutside) continue;
      double *a = sums(c);
      a[0] += sphere_volume(v.radius[k]);
      a[1] += v.mass[k] * v.vx[k], a[2] += v.mass[k] * v.vy[k], a[3] += v.mass[k] * v.vz[k];
    }
    count_sample();
  }

  // time-averaged value of slot s in cell c, per cell volume (eps_s or flux)
  double avg(const SampleGrid &g, size_t c, size_t s) const {
    return samples() ? sums(c)[s] / (g.cell_volume() * static_cast<double>(samples())) : NAN;
  }

  void write(const SampleGrid &g) const {
    std::string cells =
        "x [m],y [m],z [m],eps_s [1],flux_x [kg/(m^2 s)],flux_y [kg/(m^2 s)],flux_z "
        "[kg/(m^2 s)]\n";
    for (size_t iz = 0; iz < g.n[2]; ++iz)
      for (size_t iy = 0; iy < g.n[1]; ++iy)
        for (size_t ix = 0; ix < g.n[0]; ++ix) {
          const size_t c = ix + g.n[0] * (iy + g.n[1] * iz);
          cells += csv_row({g.centre(0, ix), g.centre(1, iy), g.centre(2, iz), avg(g, c, 0), avg(g, c, 1),
                            avg(g, c, 2), avg(g, c, 3)});
        }
    std::string prof = "height [m],x [m],flux_x [kg/(m^2 s)],flux_z [kg/(m^2 s)],eps_s [1]\n";
    for (double h : heights_) {
      const size_t iz = g.layer(h);
      if (iz == SampleGrid::kOutside) continue;
      for (size_t ix = 0; ix < g.n[0]; ++ix) {
        double fx = 0, fz = 0, eps = 0;
        for (size_t iy = 0; iy < g.n[1]; ++iy) {
          const size_t c = ix + g.n[0] * (iy + g.n[1] * iz);
          fx += avg(g, c, 1), fz += avg(g, c, 3), eps += avg(g, c, 0);
        }
        const double inv = 1.0 / static_cast<double>(g.n[1]);
        prof += csv_row({h, g.centre(0, ix), fx * inv, fz * inv, eps * inv});
      }
    }
    const wb::sdk::Host h = host();
    h.write_file("mass_flux_cells.csv", cells);
    h.write_file("mass_flux_profile.csv", prof);
  }

  std::string observables(const SampleGrid &g) const {
    nlohmann::json prof = nlohmann::json::array();
    for (double h : heights_) {
      const size_t iz = g.layer(h);
      nlohmann::json e = {{"height", h}};
      if (iz == SampleGrid::kOutside || samples() == 0) {
        e["up_flow"] = e["down_flow"] = e["net_flow"] = nullptr;
      } else {
        double up = 0, down = 0;
        const double area = g.dx[0] * g.dx[1];
        for (size_t iy = 0; iy < g.n[1]; ++iy)
          for (size_t ix = 0; ix < g.n[0]; ++ix) {
            const double fz = avg(g, ix + g.n[0] * (iy + g.n[1] * iz), 3);
            (fz > 0 ? up : down) += fz * area;
          }
        e["up_flow"] = up, e["down_flow"] = down, e["net_flow"] = up + down;
      }
      prof.push_back(e);
    }
    return nlohmann::json{{"samples", samples()}, {"profiles", prof}}.dump();
  }

  std::array<size_t, 3> cells_;
  std::vector<double> heights_;
};

}  // namespace

wb_model_desc mass_flux_model() {
  return wb::sdk::analysis_model<MassFlux>("mass_flux", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
