// Gas solver (gas.hpp): invalid settings and inputs give InputError naming the path, a
// pressure solve that cannot converge gives SolverError, and save_state/load_state
// round-trips bitwise.
#include <gtest/gtest.h>

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/gas.hpp>

#include "gas_cases.hpp"

#include <cmath>
#include <limits>

using namespace wetbed;
using namespace wetbed::gas;
using namespace wetbed::gas::test;

namespace {
GasSettings valid() { return column({4, 2, 10}, {0.04, 0.02, 0.1}, 1.0); }

// The issue paths an InputError carries for settings s ("" when none is thrown).
std::vector<std::string> issue_paths(const GasSettings &s) {
  try {
    GasSolver g(s);
  } catch (const InputError &e) {
    std::vector<std::string> out;
    for (const Issue &i : e.issues()) out.push_back(i.path);
    return out;
  }
  return {};
}

bool has(const std::vector<std::string> &v, const std::string &path) {
  return std::find(v.begin(), v.end(), path) != v.end();
}
}  // namespace

TEST(GasSettings, ValidSettingsConstruct) { EXPECT_NO_THROW(GasSolver g(valid())); }

TEST(GasSettings, EachInvalidSettingIsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*edit)(GasSettings &);
    const char *path;
  };
  const Case cases[] = {
      {[](GasSettings &s) { s.cells[1] = 0; }, "fluid.cells[1]"},
      {[](GasSettings &s) { s.hi[2] = s.lo[2]; }, "fluid.hi[2]"},
      {[](GasSettings &s) { s.density = 0; }, "fluid.density"},
      {[](GasSettings &s) { s.viscosity = -1e-5; }, "fluid.viscosity"},
      {[](GasSettings &s) { s.model = 'C'; }, "fluid.model"},
      {[](GasSettings &s) { s.linear_solver = "gmres"; }, "fluid.linear_solver"},
      {[](GasSettings &s) { s.tolerance = 0; }, "fluid.tolerance"},
      {[](GasSettings &s) { s.max_iterations = 0; }, "fluid.max_iterations"},
      {[](GasSettings &s) { s.momentum_tolerance = 2; }, "fluid.momentum_tolerance"},
      {[](GasSettings &s) { s.faces[int(FaceId::z_min)].patches.clear(); }, "fluid.faces.z_min.patches"},
      {[](GasSettings &s) { s.faces[int(FaceId::z_min)].patches[0].velocity = -1; },
       "fluid.faces.z_min.patches[0].velocity"},
      {[](GasSettings &s) {
         s.faces[int(FaceId::z_min)].patches[0] = InletPatch{{1.0, 0}, {2.0, 1}, 1};
       },
       "fluid.faces.z_min.patches[0]"},
      {[](GasSettings &s) {
         s.faces[int(FaceId::z_min)].patches = {InletPatch{{0, 0}, {0.03, 1}, 1},
                                                InletPatch{{0.02, 0}, {0.04, 1}, 1}};
       },
       "fluid.faces.z_min.patches[1]"},
      {[](GasSettings &s) { s.faces[int(FaceId::z_min)].rest = FaceKind::pressure_outlet; },
       "fluid.faces.z_min.rest"},
      {[](GasSettings &s) { s.faces[int(FaceId::x_min)].patches = {InletPatch{}}; },
       "fluid.faces.x_min.patches"},
      {[](GasSettings &s) { s.faces[int(FaceId::z_max)].kind = FaceKind::no_slip; }, "fluid.faces"},
      {[](GasSettings &s) {
         s.faces[int(FaceId::x_max)].kind = FaceKind::pressure_outlet;
         s.cells[0] = 1;
       },
       "fluid.faces.x_max.kind"},
  };
  for (const Case &c : cases) {
    GasSettings s = valid();
    c.edit(s);
    const auto paths = issue_paths(s);
    EXPECT_TRUE(has(paths, c.path)) << c.path << " not reported (" << paths.size() << " issues)";
  }
  // every issue at once, under the caller's scene path
  GasSettings s = valid();
  s.scene_path = "scene.fluid";
  s.density = nan;
  s.viscosity = nan;
  const auto paths = issue_paths(s);
  EXPECT_TRUE(has(paths, "scene.fluid.density"));
  EXPECT_TRUE(has(paths, "scene.fluid.viscosity"));
}

TEST(GasSettings, InvalidInputsAreRejected) {
  GasSolver g(valid());
  const std::size_t n = g.n_cells();
  EXPECT_THROW(g.set_void_fraction(std::vector<double>(n - 1, 0.5)), InputError);
  EXPECT_THROW(g.set_void_fraction(std::vector<double>(n, 0.0)), InputError);
  EXPECT_THROW(g.set_void_fraction(std::vector<double>(n, 1.5)), InputError);
  EXPECT_THROW(g.set_void_fraction(std::vector<double>(n, std::nan(""))), NonFiniteError);
  const std::vector<double> zero(n, 0.0), neg(n, -1.0), nanv(n, std::nan(""));
  EXPECT_THROW(g.set_exchange(neg, zero, zero, zero), InputError);
  EXPECT_THROW(g.set_exchange(zero, nanv, zero, zero), NonFiniteError);
  EXPECT_THROW(g.set_exchange(zero, zero, std::vector<double>(2, 0.0), zero), InputError);
  EXPECT_THROW(g.advance(0.0), InputError);
  EXPECT_THROW(g.advance(-1e-3), InputError);
}

TEST(GasSettings, UnconvergedPressureSolveIsASolverError) {
  // ("cg" with its exact lagged-Cholesky preconditioner converges in one or two iterations,
  // so the failure is provoked with ILUT BiCGSTAB and one iteration)
  GasSettings s = column({6, 2, 60}, {0.06, 0.02, 0.6}, 2.0);
  s.linear_solver = "bicgstab";
  s.max_iterations = 1;
  s.tolerance = 1e-14;
  GasSolver g(s);
  try {
    g.advance(1e-3);
    FAIL() << "expected SolverError";
  } catch (const SolverError &e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pressure"), std::string::npos) << what;
    EXPECT_NE(what.find("cell ("), std::string::npos) << what;
  }
}

// Advancing after load_state gives bitwise the fields of the uninterrupted run.
TEST(GasState, SaveLoadRoundTripIsBitwise) {
  GasSettings s = column({5, 2, 12}, {0.05, 0.02, 0.12}, 3.0, FaceKind::no_slip, FaceKind::no_slip);
  auto run = [&](GasSolver &g, int from, int to) {
    for (int step = from; step < to; ++step) {
      std::vector<double> eps(g.n_cells()), k(g.n_cells()), sx(g.n_cells(), 0.0), sz(g.n_cells());
      for (std::size_t c = 0; c < eps.size(); ++c) {
        eps[c] = 0.6 + 0.3 * std::sin(0.3 * double(c) + 0.2 * step);
        k[c] = 50.0 * (1 - eps[c]);
        sz[c] = 3.0 * std::cos(0.1 * double(c));
      }
      g.set_void_fraction(eps);
      g.set_exchange(k, sx, sx, sz);
      g.advance(1e-3);
    }
  };
  GasSolver a(s), b(s);
  run(a, 0, 6);
  const std::string state = a.save_state();
  run(a, 6, 10);
  b.load_state(state);
  EXPECT_EQ(b.save_state(), state);
  run(b, 6, 10);
  EXPECT_EQ(a.save_state(), b.save_state());
  for (std::size_t i = 0; i < a.w_face().size(); ++i) ASSERT_EQ(a.w_face()[i], b.w_face()[i]);
  for (std::size_t i = 0; i < a.n_cells(); ++i) ASSERT_EQ(a.p()[i], b.p()[i]);

  GasSolver other(column({5, 2, 13}, {0.05, 0.02, 0.13}, 3.0));
  EXPECT_THROW(other.load_state(state), InputError);
  EXPECT_THROW(b.load_state(state.substr(0, state.size() / 2)), InputError);
}
