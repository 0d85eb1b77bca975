// vtk: the .vtp snapshots and the .pvd collection. The XML structure is parsed here and
// the appended binary block decoded by hand (offsets, UInt64 headers, every array's
// values); a second test hands the files to the real VTK reader (Python vtk).
#include "test_analysis_support.hpp"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace analysis_test;
namespace pt = boost::property_tree;

namespace {

pt::ptree parse_xml(const std::string &text) {
  std::istringstream in(text);
  pt::ptree tree;
  pt::read_xml(in, tree);
  return tree;
}

// A .vtp with raw appended data: the XML part (up to the block) and the block.
struct Vtp {
  pt::ptree xml;
  std::string block;  // the bytes after '_'
  std::string tail;   // what follows the block

  explicit Vtp(const std::string &file) {
    const std::string open = "<AppendedData encoding=\"raw\">";
    const auto a = file.find(open);
    if (a == std::string::npos) throw std::runtime_error("no raw AppendedData element");
    const auto us = file.find('_', a + open.size());
    if (us == std::string::npos) throw std::runtime_error("no '_' marking the block");
    // Everything but the binary block is well-formed XML.
    xml = parse_xml(file.substr(0, a) + "</VTKFile>\n");
    const std::string close = "\n  </AppendedData>\n</VTKFile>\n";
    if (file.size() < close.size() || file.compare(file.size() - close.size(), close.size(), close) != 0)
      throw std::runtime_error("file does not end with the closing tags");
    block = file.substr(us + 1, file.size() - close.size() - us - 1);
    tail = close;
  }

  const pt::ptree &piece() const { return xml.get_child("VTKFile.PolyData.Piece"); }

  // Decodes array `name` below `section` ("PointData", "Points", "Verts", or the
  // PolyData "FieldData"), checking its byte count.
  template <class T>
  std::vector<T> array(const pt::ptree &section, const std::string &name, const char *type, int components,
                       size_t tuples) const {
    for (const auto &child : section) {
      const std::string &tag = child.first;
      const pt::ptree &node = child.second;
      if (tag != "DataArray" || node.get<std::string>("<xmlattr>.Name") != name) continue;
      EXPECT_EQ(node.get<std::string>("<xmlattr>.type"), type) << name;
      EXPECT_EQ(node.get<std::string>("<xmlattr>.format"), "appended") << name;
      EXPECT_EQ(node.get<int>("<xmlattr>.NumberOfComponents", 1), components) << name;
      const size_t off = node.get<size_t>("<xmlattr>.offset");
      uint64_t bytes = 0;
      if (off + sizeof bytes > block.size()) throw std::runtime_error(name + ": offset past end");
      std::memcpy(&bytes, block.data() + off, sizeof bytes);
      EXPECT_EQ(bytes, tuples * static_cast<size_t>(components) * sizeof(T)) << name;
      if (off + sizeof bytes + bytes > block.size()) throw std::runtime_error(name + ": data past end");
      std::vector<T> out(bytes / sizeof(T));
      if (bytes) std::memcpy(out.data(), block.data() + off + sizeof bytes, bytes);
      return out;
    }
    throw std::runtime_error("no DataArray " + name);
  }
};

std::vector<double> interleave(const std::vector<double> &a, const std::vector<double> &b,
                               const std::vector<double> &c) {
  std::vector<double> out;
  for (size_t k = 0; k < a.size(); ++k) out.insert(out.end(), {a[k], b[k], c[k]});
  return out;
}

void check_snapshot(const fs::path &file, const State &s) {
  const Vtp vtp(slurp(file));
  const auto &root = vtp.xml.get_child("VTKFile.<xmlattr>");
  EXPECT_EQ(root.get<std::string>("type"), "PolyData");
  EXPECT_EQ(root.get<std::string>("header_type"), "UInt64");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  EXPECT_EQ(root.get<std::string>("byte_order"), "BigEndian");
#else
  EXPECT_EQ(root.get<std::string>("byte_order"), "LittleEndian");
#endif
  const size_t n = s.id.size();
  const auto &piece = vtp.piece();
  EXPECT_EQ(piece.get<size_t>("<xmlattr>.NumberOfPoints"), n);
  EXPECT_EQ(piece.get<size_t>("<xmlattr>.NumberOfVerts"), n);

  const auto &fd = vtp.xml.get_child("VTKFile.PolyData.FieldData");
  EXPECT_EQ(vtp.array<double>(fd, "TimeValue", "Float64", 1, 1), std::vector<double>{s.v.time});

  const auto &pd = piece.get_child("PointData");
  EXPECT_EQ(vtp.array<uint64_t>(pd, "id", "UInt64", 1, n), s.id);
  EXPECT_EQ(vtp.array<double>(pd, "radius", "Float64", 1, n), s.radius);
  EXPECT_EQ(vtp.array<double>(pd, "mass", "Float64", 1, n), s.mass);
  EXPECT_EQ(vtp.array<double>(pd, "velocity", "Float64", 3, n), interleave(s.vx, s.vy, s.vz));
  EXPECT_EQ(vtp.array<double>(pd, "angular_velocity", "Float64", 3, n), interleave(s.wx, s.wy, s.wz));
  EXPECT_EQ(vtp.array<double>(pd, "force", "Float64", 3, n), interleave(s.fx, s.fy, s.fz));
  EXPECT_EQ(vtp.array<int32_t>(pd, "set", "Int32", 1, n), s.set);
  EXPECT_EQ(vtp.array<double>(piece.get_child("Points"), "Points", "Float64", 3, n),
            interleave(s.x, s.y, s.z));
  std::vector<int64_t> conn(n), offs(n);
  for (size_t k = 0; k < n; ++k) conn[k] = static_cast<int64_t>(k), offs[k] = static_cast<int64_t>(k + 1);
  EXPECT_EQ(vtp.array<int64_t>(piece.get_child("Verts"), "connectivity", "Int64", 1, n), conn);
  EXPECT_EQ(vtp.array<int64_t>(piece.get_child("Verts"), "offsets", "Int64", 1, n), offs);
}

struct Listed {
  std::string file;
  double time;
};

std::vector<Listed> collection(const fs::path &pvd) {
  const pt::ptree tree = parse_xml(slurp(pvd));
  EXPECT_EQ(tree.get<std::string>("VTKFile.<xmlattr>.type"), "Collection");
  std::vector<Listed> out;
  for (const auto &[tag, node] : tree.get_child("VTKFile.Collection"))
    if (tag == "DataSet")
      out.push_back({node.get<std::string>("<xmlattr>.file"),
                     std::strtod(node.get<std::string>("<xmlattr>.timestep").c_str(), nullptr)});
  return out;
}

// Python with the Debian vtk module: $WETBED_PYTHON, else the system interpreter (a
// pyenv/venv python3 first on PATH does not see Debian's dist-packages).
std::string python() {
  if (const char *p = std::getenv("WETBED_PYTHON"); p && *p) return p;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

// Runs a command, returns (exit status, stdout).
std::pair<int, std::string> run_command(const std::string &cmd) {
  std::string out;
  FILE *p = ::popen(cmd.c_str(), "r");
  if (!p) return {-1, ""};
  char buf[4096];
  for (size_t r; (r = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, r);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace

TEST(AnalysisVtk, SnapshotsParseAndHoldTheState) {
  State s(6);
  ModelRun run("vtk");
  std::vector<State> taken;
  for (int call = 0; call < 3; ++call) {
    const auto obs = run.analyze(s.sync());
    EXPECT_EQ(obs.at("snapshots").get<int>(), call + 1);
    EXPECT_EQ(obs.at("collection").get<std::string>(), "vtk/particles.pvd");
    taken.push_back(s);
    s.advance(25);
    if (call == 1) s.remove(2);  // a particle leaves: the next snapshot has 5 points
  }
  s.v.final_call = 1;  // a new step: write_final (default) adds a snapshot
  run.analyze(s.sync());
  taken.push_back(s);

  char name[64];
  for (size_t k = 0; k < taken.size(); ++k) {
    std::snprintf(name, sizeof name, "particles_%06zu.vtp", k);
    SCOPED_TRACE(name);
    check_snapshot(run.dir() / "vtk" / name, taken[k]);
  }
  const auto listed = collection(run.dir() / "vtk" / "particles.pvd");
  ASSERT_EQ(listed.size(), taken.size());
  for (size_t k = 0; k < taken.size(); ++k) {
    std::snprintf(name, sizeof name, "particles_%06zu.vtp", k);
    EXPECT_EQ(listed[k].file, name);
    EXPECT_EQ(listed[k].time, taken[k].v.time);  // %.17g: exact
  }
  // nothing else in the folder: no temporary files left behind
  size_t files = 0;
  for (const auto &e : fs::directory_iterator(run.dir() / "vtk")) files += e.is_regular_file();
  EXPECT_EQ(files, taken.size() + 1);
}

TEST(AnalysisVtk, FinalCallRules) {
  {
    State s(2);
    ModelRun run("vtk", {{"folder", "snaps/p"}});
    run.analyze(s.sync());
    s.v.final_call = 1;  // same step as the last snapshot: none added
    EXPECT_EQ(run.analyze(s.sync()).at("snapshots").get<int>(), 1);
    EXPECT_EQ(collection(run.dir() / "snaps" / "p" / "particles.pvd").size(), 1u);
  }
  {
    State s(2);
    ModelRun run("vtk", {{"write_final", false}});
    run.analyze(s.sync());
    s.advance(10);
    s.v.final_call = 1;  // write_final off: none added even at a new step
    EXPECT_EQ(run.analyze(s.sync()).at("snapshots").get<int>(), 1);
    EXPECT_FALSE(fs::exists(run.dir() / "vtk" / "particles_000001.vtp"));
  }
  {
    State s(3);
    ModelRun run("vtk");
    s.v.final_call = 1;  // a run shorter than the first scheduled time still gets one
    EXPECT_EQ(run.analyze(s.sync()).at("snapshots").get<int>(), 1);
    check_snapshot(run.dir() / "vtk" / "particles_000000.vtp", s);
  }
  EXPECT_NE(create_error("vtk", {{"folder", "/tmp/x"}}).find("relative"), std::string::npos);
  EXPECT_NE(create_error("vtk", {{"folder", "a/../../x"}}).find("relative"), std::string::npos);
}

TEST(AnalysisVtk, RealVtkReaderReadsTheSeries) {
  State s(9);
  for (auto &id : s.id) id += 100;  // ids 100..108: the reader must report this range
  s.sync();
  ModelRun run("vtk");
  run.analyze(s.sync());
  const State first = s;
  s.advance(40);
  s.remove(0);  // id 100 leaves
  run.analyze(s.sync());
  State empty(0);  // an empty domain still gives a readable file
  empty.v.step = 80, empty.v.time = 8e-4;
  run.analyze(empty.sync());

  const std::string script = std::string(WETBED_SOURCE_DIR) + "/tools/read_vtk_check.py";
  const auto [rc, text] =
      run_command(python() + " '" + script + "' '" + (run.dir() / "vtk" / "particles.pvd").string() + "'");
  ASSERT_EQ(rc, 0) << "read_vtk_check.py failed (exit 3 = python3-vtk9 missing for " << python()
                   << "): " << text;
  const auto j = nlohmann::json::parse(text);
  const auto &sets = j.at("datasets");
  ASSERT_EQ(sets.size(), 3u) << text;

  const auto &a = sets[0];
  EXPECT_EQ(a.at("points").get<int>(), 9);
  EXPECT_EQ(a.at("verts").get<int>(), 9);
  EXPECT_EQ(a.at("timestep").get<double>(), 0.0);
  EXPECT_EQ(a.at("time").get<double>(), 0.0);
  const auto &ids = a.at("arrays").at("id");
  EXPECT_EQ(ids.at("tuples").get<int>(), 9);
  EXPECT_EQ(ids.at("range"), nlohmann::json::array({100.0, 108.0}));
  EXPECT_EQ(a.at("arrays").at("set").at("range"), nlohmann::json::array({0.0, 1.0}));
  EXPECT_EQ(a.at("arrays").at("velocity").at("components").get<int>(), 3);
  EXPECT_EQ(a.at("arrays").at("velocity").at("first"),
            nlohmann::json::array({first.vx[0], first.vy[0], first.vz[0]}));
  EXPECT_EQ(a.at("arrays").at("radius").at("range"),
            nlohmann::json::array({first.radius.front(), first.radius.back()}));
  EXPECT_EQ(a.at("first_point"), nlohmann::json::array({first.x[0], first.y[0], first.z[0]}));
  for (const char *name : {"mass", "angular_velocity", "force"})
    EXPECT_TRUE(a.at("arrays").contains(name)) << name;

  const auto &b = sets[1];
  EXPECT_EQ(b.at("points").get<int>(), 8);
  EXPECT_EQ(b.at("arrays").at("id").at("range"), nlohmann::json::array({101.0, 108.0}));
  EXPECT_EQ(b.at("timestep").get<double>(), s.v.time);
  EXPECT_EQ(b.at("time").get<double>(), s.v.time);

  EXPECT_EQ(sets[2].at("points").get<int>(), 0);
  EXPECT_EQ(sets[2].at("timestep").get<double>(), 8e-4);
}
