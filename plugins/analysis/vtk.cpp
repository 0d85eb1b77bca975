// vtk: particle snapshots as VTK XML PolyData (.vtp) plus a ParaView collection (.pvd).
#include "analysis.hpp"
#include "vtk_xml.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Particle snapshots for ParaView. Each call writes FOLDER/particles_NNNNNN.vtp "
    "(NNNNNN = snapshot index from 0) as VTK XML PolyData, format version 1.0, binary "
    "'appended' data with raw encoding (header_type UInt64, byte_order of the machine): "
    "every array is stored as a UInt64 byte count followed by the native bytes, which is "
    "compact and needs no encoding pass (VTK's own default is compressed base64; raw is "
    "chosen for write speed and because any VTK >= 6 reads it). Points: particle centres "
    "(m). One vertex cell per particle so that every representation shows them. Point "
    "data: id (UInt64, insertion order 0..N-1), radius (m), mass (kg), velocity (m/s, 3), "
    "angular_velocity (rad/s, 3), force (N, 3; total force of the last evaluation), set "
    "(Int32, index of the particle set). Field data TimeValue (s) holds the simulated "
    "time. After every snapshot FOLDER/particles.pvd is rewritten atomically; it lists "
    "every snapshot with its simulated time (timestep attribute, s), so ParaView opens "
    "the whole series at once. With write_final, the final call writes one more snapshot "
    "unless the last one was taken at the same step.";

const wb_param kParams[] = {
    wb::sdk::text("folder", "\"vtk\"",
                  "Folder below the run's output folder for the .vtp files and the .pvd "
                  "collection."),
    wb::sdk::flag("write_final", "true",
                  "Also write a snapshot on the final call, unless the final time already "
                  "has one."),
};

// Interleaves three component arrays into x0 y0 z0 x1 y1 z1 ...
std::vector<double> interleave(const double *a, const double *b, const double *c, size_t n) {
  std::vector<double> out(3 * n);
  for (size_t k = 0; k < n; ++k) {
    out[3 * k] = a[k];
    out[3 * k + 1] = b[k];
    out[3 * k + 2] = c[k];
  }
  return out;
}

struct Snapshot {
  std::string file;  // relative to the folder
  double time;
  uint64_t step;
};

class VtkWriter {
 public:
  VtkWriter(const wb::sdk::Params &p, const wb_host *host)
      : host_(host), folder_(p.text("folder")), write_final_(p.flag("write_final")) {
    while (!folder_.empty() && folder_.back() == '/') folder_.pop_back();
    if (!folder_.empty()) {
      check_relative("vtk", "folder", folder_);
      prefix_ = folder_ + "/";
    }
  }

  const char *analyze(const wb_state_view &v) {
    const bool already = !snaps_.empty() && snaps_.back().step == v.step;
    if (!v.final_call || (write_final_ && !already)) write_snapshot(v);
    observables_ = "{\"snapshots\":" + std::to_string(snaps_.size()) + ",\"collection\":\"" + prefix_ +
                   "particles.pvd\"}";
    return observables_.c_str();
  }

  // checkpoints: the snapshots written so far (the collection file lists them)
  std::string wb_state_buffer_;
  std::string save_state() const {
    nlohmann::json a = nlohmann::json::array();
    for (const Snapshot &sn : snaps_) a.push_back({sn.file, sn.time, sn.step});
    return nlohmann::json{{"snapshots", a}, {"observables", observables_}}.dump();
  }
  void load_state(const std::string &s) {
    const auto j = nlohmann::json::parse(s);
    snaps_.clear();
    for (const auto &e : j.at("snapshots"))
      snaps_.push_back({e.at(0).get<std::string>(), e.at(1).get<double>(), e.at(2).get<uint64_t>()});
    observables_ = j.at("observables").get<std::string>();
  }

 private:
  void write_snapshot(const wb_state_view &v) {
    const size_t n = v.n;
    const char *m = "vtk";
    need(m, "id", v.id, n);
    need(m, "x", v.x, n), need(m, "y", v.y, n), need(m, "z", v.z, n);
    need(m, "vx", v.vx, n), need(m, "vy", v.vy, n), need(m, "vz", v.vz, n);
    need(m, "wx", v.wx, n), need(m, "wy", v.wy, n), need(m, "wz", v.wz, n);
    need(m, "fx", v.fx, n), need(m, "fy", v.fy, n), need(m, "fz", v.fz, n);
    need(m, "radius", v.radius, n), need(m, "mass", v.mass, n), need(m, "set", v.set, n);

    char name[64];
    std::snprintf(name, sizeof name, "particles_%06zu.vtp", snaps_.size());

    AppendedBlock b;
    const std::string ns = std::to_string(n);
    const char *in = "        ";  // indentation of the point-data arrays
    const double t = v.time;
    std::string x = "<?xml version=\"1.0\"?>\n";
    x += std::string("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"") + kByteOrder +
         "\" header_type=\"UInt64\">\n";
    x += "  <PolyData>\n";
    x += "    <FieldData>\n      ";
    x += b.array("Float64", "TimeValue", 1, &t, sizeof t, " NumberOfTuples=\"1\"");
    x += "    </FieldData>\n";
    x += "    <Piece NumberOfPoints=\"" + ns + "\" NumberOfVerts=\"" + ns +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    x += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    x += in + b.array("UInt64", "id", 1, v.id, n * sizeof(uint64_t));
    x += in + b.array("Float64", "radius", 1, v.radius, n * sizeof(double));
    x += in + b.array("Float64", "mass", 1, v.mass, n * sizeof(double));
    std::vector<double> tmp = interleave(v.vx, v.vy, v.vz, n);
    x += in + b.array("Float64", "velocity", 3, tmp.data(), tmp.size() * sizeof(double));
    tmp = interleave(v.wx, v.wy, v.wz, n);
    x += in + b.array("Float64", "angular_velocity", 3, tmp.data(), tmp.size() * sizeof(double));
    tmp = interleave(v.fx, v.fy, v.fz, n);
    x += in + b.array("Float64", "force", 3, tmp.data(), tmp.size() * sizeof(double));
    x += in + b.array("Int32", "set", 1, v.set, n * sizeof(int32_t));
    x += "      </PointData>\n";
    x += "      <Points>\n";
    tmp = interleave(v.x, v.y, v.z, n);
    x += in + b.array("Float64", "Points", 3, tmp.data(), tmp.size() * sizeof(double));
    x += "      </Points>\n";
    x += "      <Verts>\n";
    std::vector<int64_t> conn(n), offs(n);
    for (size_t k = 0; k < n; ++k) {
      conn[k] = static_cast<int64_t>(k);
      offs[k] = static_cast<int64_t>(k + 1);
    }
    x += in + b.array("Int64", "connectivity", 1, conn.data(), n * sizeof(int64_t));
    x += in + b.array("Int64", "offsets", 1, offs.data(), n * sizeof(int64_t));
    x += "      </Verts>\n";
    x += "    </Piece>\n";
    x += "  </PolyData>\n";
    x += b.element();
    x += "</VTKFile>\n";

    wb::sdk::Host h(host_);
    h.write_file(prefix_ + name, x);
    snaps_.push_back({name, v.time, v.step});
    h.write_file(prefix_ + "particles.pvd", collection());
  }

  std::string collection() const {
    std::string s = "<?xml version=\"1.0\"?>\n";
    s += std::string("<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"") + kByteOrder +
         "\" header_type=\"UInt64\">\n  <Collection>\n";
    for (const Snapshot &sn : snaps_)
      s += "    <DataSet timestep=\"" + fmt_g17(sn.time) + "\" group=\"\" part=\"0\" file=\"" + sn.file +
           "\"/>\n";
    s += "  </Collection>\n</VTKFile>\n";
    return s;
  }

  const wb_host *host_;
  std::string folder_, prefix_;
  bool write_final_;
  std::vector<Snapshot> snaps_;
  std::string observables_;
};

}  // namespace

wb_model_desc vtk_model() { return wb::sdk::analysis_model<VtkWriter>("vtk", "1.0.0", kDoc, kParams); }

}  // namespace wb::analysis
