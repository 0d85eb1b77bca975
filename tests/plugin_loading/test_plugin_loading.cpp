// Loader tests: every deliberately broken library in broken/ is refused with its
// documented one-line reason and the process survives; the good library is found,
// listed with its schema, and its models run through the registry.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/plugin_abi.h>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using wetbed::PluginRegistry;

const std::string kBroken = WB_LOADER_BROKEN_DIR;
const std::string kGood = WB_LOADER_GOOD_DIR;
const std::string kGoodLib = kGood + "/libwbt_good.so";

std::string broken(const std::string &name) {
  return fs::canonical(kBroken + "/lib" + name + ".so").string();
}

std::string failures_text(const PluginRegistry &r) {
  std::string s;
  for (const auto &f : r.failures()) s += f.path + ": " + f.reason + "\n";
  return s;
}

// A fresh, empty temporary folder per test.
fs::path temp_dir(const std::string &tag) {
  fs::path d = fs::temp_directory_path() / ("wetbed_loader_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_bytes(const fs::path &p, const std::vector<char> &bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::vector<char> read_bytes(const fs::path &p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::string host_hard_fingerprint() {
  const std::string fp = WB_BUILD_FINGERPRINT;
  return fp.substr(0, fp.find('|'));
}

// ---- the good library --------------------------------------------------------------------

TEST(GoodPlugin, LoadsAndIsFound) {
  PluginRegistry r;
  ASSERT_TRUE(r.load_library(kGoodLib)) << failures_text(r);
  EXPECT_TRUE(r.failures().empty()) << failures_text(r);
  const auto *spring = r.find("loader_test_spring");
  ASSERT_NE(spring, nullptr);
  EXPECT_EQ(spring->desc->stage, WB_STAGE_CONTACT_NORMAL);
  EXPECT_EQ(spring->family, "loader_test");
  EXPECT_EQ(spring->library_path, fs::canonical(kGoodLib).string());
  ASSERT_NE(r.find("loader_test_probe"), nullptr);
  EXPECT_EQ(r.models().size(), 2u);
  ASSERT_EQ(r.models(WB_STAGE_ANALYSIS).size(), 1u);
  EXPECT_STREQ(r.models(WB_STAGE_ANALYSIS)[0]->desc->name, "loader_test_probe");
  EXPECT_TRUE(r.models(WB_STAGE_COHESION).empty());
  EXPECT_EQ(r.find("nope"), nullptr);
}

TEST(GoodPlugin, ListedInJsonWithItsSchema) {
  PluginRegistry r;
  r.load_directories({kGood});
  const auto j = r.to_json();
  ASSERT_EQ(j["models"].size(), 2u) << j.dump(1);
  // sorted by stage: contact.normal (1) before analysis (20)
  const auto &m = j["models"][0];
  EXPECT_EQ(m["name"], "loader_test_spring");
  EXPECT_EQ(m["version"], "1.2.3");
  EXPECT_EQ(m["stage"], "contact.normal");
  EXPECT_EQ(m["family"], "loader_test");
  EXPECT_EQ(m["library"], fs::canonical(kGoodLib).string());
  EXPECT_EQ(m["fields_read"], nlohmann::json::array({"liquid"}));
  EXPECT_EQ(m["history_slots"], 2);
  ASSERT_EQ(m["knobs"].size(), 1u);
  EXPECT_EQ(m["knobs"][0]["param"], "order");
  ASSERT_EQ(m["params"].size(), 6u);

  const auto &k = m["params"][0];
  EXPECT_EQ(k["name"], "k");
  EXPECT_EQ(k["type"], "number");
  EXPECT_EQ(k["unit"], "N/m");
  EXPECT_EQ(k["min"], 0.0);
  EXPECT_FALSE(k.contains("max")) << "an infinite bound is omitted";
  EXPECT_EQ(k["min_exclusive"], true);
  EXPECT_EQ(k["max_exclusive"], false);
  EXPECT_EQ(k["required"], true);
  EXPECT_TRUE(k["default"].is_null());
  EXPECT_EQ(k["doc"], "spring stiffness");

  EXPECT_EQ(m["params"][1]["type"], "integer");
  EXPECT_EQ(m["params"][1]["min"], 1.0);
  EXPECT_EQ(m["params"][1]["max"], 4.0);
  EXPECT_EQ(m["params"][1]["default"], 1);
  EXPECT_EQ(m["params"][2]["type"], "bool");
  EXPECT_EQ(m["params"][2]["default"], true);
  EXPECT_EQ(m["params"][3]["type"], "string");
  EXPECT_EQ(m["params"][3]["choices"], nlohmann::json::array({"linear", "hertz"}));
  EXPECT_EQ(m["params"][3]["default"], "linear");
  EXPECT_EQ(m["params"][4]["type"], "number_list");
  EXPECT_EQ(m["params"][4]["default"], nlohmann::json::array({0.25, 0.75}));
  EXPECT_EQ(m["params"][5]["type"], "integer_list");
  EXPECT_EQ(m["params"][5]["default"], nlohmann::json::array());

  EXPECT_EQ(j["models"][1]["name"], "loader_test_probe");
  EXPECT_EQ(j["models"][1]["stage"], "analysis");
  EXPECT_TRUE(j["failures"].empty());
  EXPECT_EQ(j["searched"], nlohmann::json::array({fs::canonical(kGood).string()}));
  EXPECT_EQ(j["host"]["abi_major"], WB_ABI_MAJOR);

  const auto d = r.describe("loader_test_spring");
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(*d, m);
  EXPECT_FALSE(r.describe("loader_test_sprung").has_value());
}

TEST(GoodPlugin, ParamDefaultParsesTheDefaultJson) {
  PluginRegistry r;
  ASSERT_TRUE(r.load_library(kGoodLib));
  const wb_model_desc &d = *r.find("loader_test_spring")->desc;
  EXPECT_TRUE(wetbed::param_default(d.params[0]).is_null());  // required
  EXPECT_EQ(wetbed::param_default(d.params[1]), 1);
  EXPECT_EQ(wetbed::param_default(d.params[4]), nlohmann::json::array({0.25, 0.75}));
}

TEST(GoodPlugin, ComputesThroughTheDescriptor) {
  PluginRegistry r;
  ASSERT_TRUE(r.load_library(kGoodLib));
  const double k = 2000.0;
  wetbed::ModelInstance inst(*r.find("loader_test_spring"), {{"k", k}}, nullptr);
  EXPECT_EQ(inst.label(), "loader_test_spring@1.2.3");
  EXPECT_NE(inst.self(), nullptr);

  std::vector<double> gap{-1e-4, 0.0, 2e-4}, fn(3, 0.0), e(3, 0.0);
  wb_pair_batch b{};
  b.n = 3;
  b.gap = gap.data();
  b.fn = fn.data();
  b.e_elastic = e.data();
  wb_error err{};
  ASSERT_EQ(inst.desc().compute_pairs(inst.self(), &b, &err), 0) << err.message;
  EXPECT_DOUBLE_EQ(fn[0], k * 1e-4);
  EXPECT_DOUBLE_EQ(e[0], 0.5 * k * 1e-4 * 1e-4);
  EXPECT_EQ(fn[1], 0.0);
  EXPECT_EQ(fn[2], 0.0);
}

TEST(GoodPlugin, InstanceOutlivesItsRegistry) {
  // Libraries are never unloaded: an instance keeps working after the registry that
  // loaded it is gone, and destroying it afterwards is safe.
  std::unique_ptr<wetbed::ModelInstance> inst;
  {
    PluginRegistry r;
    ASSERT_TRUE(r.load_library(kGoodLib));
    inst = std::make_unique<wetbed::ModelInstance>(*r.find("loader_test_spring"), nlohmann::json{{"k", 10.0}},
                                                   nullptr);
  }
  double gap = -0.5, fn = 0.0;
  wb_pair_batch b{};
  b.n = 1;
  b.gap = &gap;
  b.fn = &fn;
  wb_error err{};
  ASSERT_EQ(inst->desc().compute_pairs(inst->self(), &b, &err), 0);
  EXPECT_DOUBLE_EQ(fn, 5.0);
  EXPECT_EQ(inst->label(), "loader_test_spring@1.2.3");
  inst.reset();
}

TEST(GoodPlugin, UnknownModelMessage) {
  PluginRegistry r;
  ASSERT_TRUE(r.load_library(kGoodLib));
  EXPECT_EQ(r.unknown_model_message("loader_test_sprung", WB_STAGE_CONTACT_NORMAL),
            "unknown contact.normal model 'loader_test_sprung'; did you mean "
            "'loader_test_spring'? available contact.normal models: loader_test_spring");
  EXPECT_EQ(r.unknown_model_message("zzz", WB_STAGE_CONTACT_NORMAL),
            "unknown contact.normal model 'zzz'; available contact.normal models: "
            "loader_test_spring");
  EXPECT_EQ(r.unknown_model_message("loader_test_probe", WB_STAGE_CONTACT_NORMAL),
            "'loader_test_probe' is an analysis model, not a contact.normal model; "
            "available contact.normal models: loader_test_spring");
  EXPECT_EQ(r.unknown_model_message("loader_test_spring", WB_STAGE_ROLLING),
            "'loader_test_spring' is a contact.normal model, not a rolling model; "
            "available rolling models: none");
  EXPECT_EQ(r.unknown_model_message("LOADER_TEST_PROBE", std::nullopt),
            "unknown model 'LOADER_TEST_PROBE'; did you mean 'loader_test_probe'? available "
            "models: loader_test_spring, loader_test_probe");

  // with a failure on record, the message names it
  ASSERT_FALSE(r.load_library(broken("wbt_abi_major")));
  const std::string msg = r.unknown_model_message("zzz", WB_STAGE_CONTACT_NORMAL);
  EXPECT_EQ(msg,
            "unknown contact.normal model 'zzz'; available contact.normal models: "
            "loader_test_spring; libraries that failed to load: " +
                broken("wbt_abi_major") +
                ": ABI major version 3 does not match the host's 2 (rebuild the plugin "
                "against this wetbed)");
}

TEST(GoodPlugin, NothingLoadedNamesTheSearchedFolders) {
  PluginRegistry r;
  r.load_directories({"/nonexistent/wetbed/plugins"});
  EXPECT_EQ(r.unknown_model_message("x", WB_STAGE_DRAG),
            "unknown drag model 'x'; available drag models: none; searched: "
            "/nonexistent/wetbed/plugins; libraries that failed to load: "
            "/nonexistent/wetbed/plugins: folder not found");
}

// ---- refused libraries: one documented reason each -----------------------------------------

struct Refusal {
  const char *lib;
  std::string reason;
};

class Refused : public ::testing::TestWithParam<Refusal> {};

TEST_P(Refused, WithItsReason) {
  const Refusal &c = GetParam();
  PluginRegistry r;
  EXPECT_FALSE(r.load_library(broken(c.lib)));
  ASSERT_EQ(r.failures().size(), 1u) << failures_text(r);
  EXPECT_EQ(r.failures()[0].path, broken(c.lib));
  EXPECT_EQ(r.failures()[0].reason, c.reason);
  EXPECT_TRUE(r.models().empty());
  EXPECT_EQ(r.find("handmade_model"), nullptr);
}

INSTANTIATE_TEST_SUITE_P(
    Broken, Refused,
    ::testing::Values(
        // stamp: refused before the entry point runs (it would abort the process)
        Refusal{"wbt_abi_major",
                "ABI major version 3 does not match the host's 2 (rebuild the plugin against "
                "this wetbed)"},
        Refusal{"wbt_abi_minor", "ABI version 2.1 is newer than the host's 2.0 (update wetbed)"},
        Refusal{"wbt_fingerprint",
                "build fingerprint mismatch: plugin "
                "'arch=fake;ptr=8;endian=le;double=8', host '" +
                    host_hard_fingerprint() + "'"},
        // file layout
        Refusal{"wbt_plain", "not a wetbed plugin: no 'wetbed' section"},
        // descriptor
        Refusal{"wbt_entry_null", "entry point returned no descriptor"},
        Refusal{"wbt_desc_abi", "descriptor ABI 2.1 differs from the stamp's 2.0"},
        Refusal{"wbt_no_compute", "model 'handmade_model' is a contact.normal model without compute_pairs"},
        Refusal{"wbt_bad_stage", "model 'handmade_model' has invalid stage 7"},
        Refusal{"wbt_no_version", "model 'handmade_model' has no version"},
        Refusal{"wbt_desc_size", "descriptor states a model descriptor size of 0 bytes, less than the " +
                                     std::to_string(offsetof(wb_model_desc, analyze) + sizeof(void *)) +
                                     " of ABI 2.0"},
        Refusal{"wbt_param_range", "model 'handmade_model': parameter 'k' default -5 is outside (0, inf]"},
        Refusal{"wbt_param_json",
                "model 'handmade_model': parameter 'k' default '1e3 N/m' is not valid JSON"},
        Refusal{"wbt_param_dup", "model 'handmade_model': parameter 'k' is declared twice"},
        Refusal{"wbt_param_choice",
                "model 'handmade_model': parameter 'mode' default "
                "\"quadratic\" is not one of linear|hertz"},
        Refusal{"wbt_dup_models", "model 'clash_model' is defined twice in this library"}),
    [](const ::testing::TestParamInfo<Refusal> &pi) { return std::string(pi.param.lib); });

TEST(Broken, WrongAliasNamesWhatWasFound) {
  PluginRegistry r;
  EXPECT_FALSE(r.load_library(broken("wbt_wrong_alias")));
  ASSERT_EQ(r.failures().size(), 1u);
  const std::string &why = r.failures()[0].reason;
  EXPECT_EQ(why.rfind("no entry 'wetbed_plugin_entry' in section 'wetbed' (found: ", 0), 0u) << why;
  EXPECT_NE(why.find("wrong_name"), std::string::npos) << why;
  EXPECT_NE(why.find("wetbed_abi_stamp"), std::string::npos) << why;
}

TEST(Broken, WholeFolderIsScannedAndSurvived) {
  PluginRegistry r;
  r.load_directories({kBroken});
  // what loads: the clash winner, the soft-fingerprint library and the faulty one
  ASSERT_NE(r.find("clash_model"), nullptr);
  EXPECT_EQ(r.find("clash_model")->library_path, broken("wbt_clash_a"));
  EXPECT_EQ(r.find("clash_model")->family, "clash_a");
  ASSERT_NE(r.find("only_in_a"), nullptr);
  // the loser keeps its other models: only the duplicate is refused
  ASSERT_NE(r.find("only_in_b"), nullptr);
  EXPECT_EQ(r.find("only_in_b")->library_path, broken("wbt_clash_b"));
  EXPECT_NE(r.find("soft_fp_model"), nullptr);
  EXPECT_NE(r.find("throws_in_create"), nullptr);
  EXPECT_NE(r.find("fails_in_compute"), nullptr);
  EXPECT_EQ(r.find("handmade_model"), nullptr);

  std::vector<std::string> failed;
  for (const auto &f : r.failures()) failed.push_back(fs::path(f.path).filename().string());
  const std::vector<std::string> expected{
      "libwbt_abi_major.so",   "libwbt_abi_minor.so",  "libwbt_bad_stage.so",   "libwbt_clash_b.so",
      "libwbt_desc_abi.so",    "libwbt_desc_size.so",  "libwbt_dup_models.so",  "libwbt_entry_null.so",
      "libwbt_fingerprint.so", "libwbt_no_compute.so", "libwbt_no_version.so",  "libwbt_param_choice.so",
      "libwbt_param_dup.so",   "libwbt_param_json.so", "libwbt_param_range.so", "libwbt_plain.so",
      "libwbt_wrong_alias.so"};
  EXPECT_EQ(failed, expected) << failures_text(r);
  for (const auto &f : r.failures()) {
    if (f.path == broken("wbt_clash_b")) {
      EXPECT_EQ(f.reason, "model 'clash_model' is already defined by " + broken("wbt_clash_a") +
                              "; this definition is ignored");
    }
  }
  EXPECT_EQ(r.searched(), std::vector<std::string>{fs::canonical(kBroken).string()});
}

TEST(Broken, SoftFingerprintDifferenceStillLoads) {
  PluginRegistry r;
  EXPECT_TRUE(r.load_library(broken("wbt_soft_fingerprint"))) << failures_text(r);
  EXPECT_TRUE(r.failures().empty());
  EXPECT_NE(r.find("soft_fp_model"), nullptr);
}

TEST(Broken, CreateThatThrowsBecomesPluginError) {
  PluginRegistry r;
  ASSERT_TRUE(r.load_library(broken("wbt_faulty"))) << failures_text(r);
  const auto *m = r.find("throws_in_create");
  ASSERT_NE(m, nullptr);
  try {
    wetbed::ModelInstance inst(*m, {{"k", 5.0}}, nullptr);
    FAIL() << "create should have failed";
  } catch (const wetbed::PluginError &e) {
    EXPECT_EQ(std::string(e.what()), "model 'throws_in_create@1.0.0' (" + broken("wbt_faulty") +
                                         "): refusing k = 5.000000 on purpose");
  }
}

TEST(Broken, ComputeErrorIsReportedWithItsMessage) {
  PluginRegistry r;
  ASSERT_TRUE(r.load_library(broken("wbt_faulty")));
  wetbed::ModelInstance inst(*r.find("fails_in_compute"), {{"k", 1.0}}, nullptr);
  std::vector<double> gap{-1e-4, 3e-4}, fn(2, 0.0);
  wb_pair_batch b{};
  b.n = 2;
  b.gap = gap.data();
  b.fn = fn.data();
  wb_error err{};
  EXPECT_NE(inst.desc().compute_pairs(inst.self(), &b, &err), 0);
  EXPECT_STREQ(err.message, "pair 1 is not in contact");
  // and a batch it accepts still works afterwards
  b.n = 1;
  wb_error err2{};
  EXPECT_EQ(inst.desc().compute_pairs(inst.self(), &b, &err2), 0);
}

// ---- files that are not libraries ----------------------------------------------------------

TEST(Files, TruncatedAndGarbageFilesAreRefused) {
  const fs::path dir = temp_dir("files");
  const auto good = read_bytes(kGoodLib);
  ASSERT_GT(good.size(), 8192u);
  write_bytes(dir / "half.so", std::vector<char>(good.begin(), good.begin() + good.size() / 2));
  write_bytes(dir / "tail_cut.so", std::vector<char>(good.begin(), good.end() - 16));
  write_bytes(dir / "empty.so", {});
  std::mt19937 rng(42);
  std::vector<char> noise(10000);
  for (auto &c : noise) c = static_cast<char>(rng() & 0xff);
  write_bytes(dir / "noise.so", noise);
  // a valid ELF header followed by noise
  std::vector<char> header_noise(good.begin(), good.begin() + 64);
  header_noise.insert(header_noise.end(), noise.begin(), noise.end());
  write_bytes(dir / "header_noise.so", header_noise);
  write_bytes(dir / "text.so", {'I', 'N', 'P', 'U', 'T', '(', 'x', ')', '\n'});

  PluginRegistry r;
  r.load_directories({dir.string()});
  EXPECT_TRUE(r.models().empty());
  std::map<std::string, std::string> why;
  for (const auto &f : r.failures()) why[fs::path(f.path).filename().string()] = f.reason;
  EXPECT_EQ(why.size(), 6u) << failures_text(r);
  EXPECT_EQ(why["half.so"], "truncated ELF: section headers beyond end of file");
  EXPECT_EQ(why["tail_cut.so"], "truncated ELF: section headers beyond end of file");
  EXPECT_EQ(why["header_noise.so"], "truncated ELF: section headers beyond end of file");
  EXPECT_EQ(why["empty.so"], "not an ELF file");
  EXPECT_EQ(why["noise.so"], "not an ELF file");
  EXPECT_EQ(why["text.so"], "not an ELF file");
  fs::remove_all(dir);
}

TEST(Files, CorruptedSectionHeadersNeverCrash) {
  // Random bytes written over the section header table (what the pre-load inspection
  // reads). Each copy must either load or be refused with a reason; nothing crashes.
  const fs::path dir = temp_dir("corrupt");
  const auto good = read_bytes(kGoodLib);
  std::uint64_t shoff = 0;
  for (int b = 0; b < 8; ++b)
    shoff |= static_cast<std::uint64_t>(static_cast<unsigned char>(good[40 + b])) << (8 * b);
  const std::size_t shnum = static_cast<unsigned char>(good[60]) |
                            (static_cast<std::size_t>(static_cast<unsigned char>(good[61])) << 8);
  ASSERT_EQ(shoff + shnum * 64, good.size()) << "section headers expected at the end";
  std::mt19937 rng(7);
  int loaded = 0, refused = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto bytes = good;
    for (int hit = 0; hit < 4; ++hit) {
      const std::size_t at = shoff + rng() % (shnum * 64);
      bytes[at] = static_cast<char>(rng() & 0xff);
    }
    const fs::path p = dir / ("corrupt_" + std::to_string(trial) + ".so");
    write_bytes(p, bytes);
    PluginRegistry r;  // fresh: an intact copy's models must not clash with another's
    if (r.load_library(p.string())) {
      ++loaded;
      EXPECT_TRUE(r.failures().empty()) << failures_text(r);
    } else {
      ++refused;
      ASSERT_EQ(r.failures().size(), 1u);
      EXPECT_FALSE(r.failures().back().reason.empty());
    }
  }
  EXPECT_EQ(loaded + refused, 30);
  EXPECT_GT(refused, 0) << "the corruption should hit checked fields";
  fs::remove_all(dir);
}

TEST(Files, MissingFileAndFolder) {
  PluginRegistry r;
  EXPECT_FALSE(r.load_library("/nonexistent/libx.so"));
  ASSERT_EQ(r.failures().size(), 1u);
  EXPECT_EQ(r.failures()[0].path, "/nonexistent/libx.so");
  EXPECT_EQ(r.failures()[0].reason, "file not found");
  r.load_directories({"/nonexistent/dir"});
  ASSERT_EQ(r.failures().size(), 2u);
  EXPECT_EQ(r.failures()[1].path, "/nonexistent/dir");
  EXPECT_EQ(r.failures()[1].reason, "folder not found");
}

// ---- bookkeeping ---------------------------------------------------------------------------

TEST(Registry, SameFileTwiceIsANoOp) {
  const fs::path dir = temp_dir("twice");
  fs::create_symlink(fs::canonical(kGoodLib), dir / "link_to_good.so");
  PluginRegistry r;
  EXPECT_TRUE(r.load_library(kGoodLib));
  EXPECT_TRUE(r.load_library(kGoodLib));
  EXPECT_TRUE(r.load_library((dir / "link_to_good.so").string()));  // same canonical file
  r.load_directories({kGood, dir.string()});
  EXPECT_EQ(r.models().size(), 2u);
  EXPECT_TRUE(r.failures().empty()) << failures_text(r);
  // a refused file stays refused, and is recorded once
  EXPECT_FALSE(r.load_library(broken("wbt_plain")));
  EXPECT_FALSE(r.load_library(broken("wbt_plain")));
  EXPECT_EQ(r.failures().size(), 1u);
  fs::remove_all(dir);
}

TEST(Registry, SearchedKeepsOrder) {
  PluginRegistry r;
  r.load_directories({kGood, "/nonexistent/a", kBroken, kGood});
  const std::vector<std::string> expected{fs::canonical(kGood).string(), "/nonexistent/a",
                                          fs::canonical(kBroken).string()};
  EXPECT_EQ(r.searched(), expected);
}

TEST(Registry, DefaultSearchPathsStartWithTheEnvironment) {
  const char *old = std::getenv("WETBED_PLUGIN_PATH");
  const std::string saved = old ? old : "";
  ::setenv("WETBED_PLUGIN_PATH", ("/nonexistent/first::" + kGood).c_str(), 1);
  const auto paths = PluginRegistry::default_search_paths();
  ASSERT_GE(paths.size(), 2u);
  EXPECT_EQ(paths[0], "/nonexistent/first");  // listed although missing: a typo shows
  EXPECT_EQ(paths[1], kGood);                 // empty entries are skipped
  if (fs::is_directory(WETBED_TEST_PLUGIN_DIR)) {
    EXPECT_NE(std::find(paths.begin(), paths.end(), std::string(WETBED_TEST_PLUGIN_DIR)), paths.end());
  }
  if (old)
    ::setenv("WETBED_PLUGIN_PATH", saved.c_str(), 1);
  else
    ::unsetenv("WETBED_PLUGIN_PATH");
}

TEST(Registry, StageNames) {
  EXPECT_STREQ(wetbed::stage_name(WB_STAGE_CONTACT_NORMAL), "contact.normal");
  EXPECT_STREQ(wetbed::stage_name(WB_STAGE_COHESION), "cohesion");
  EXPECT_STREQ(wetbed::stage_name(WB_STAGE_CONTACT_TANGENTIAL), "contact.tangential");
  EXPECT_STREQ(wetbed::stage_name(WB_STAGE_ROLLING), "rolling");
  EXPECT_STREQ(wetbed::stage_name(WB_STAGE_DRAG), "drag");
  EXPECT_STREQ(wetbed::stage_name(WB_STAGE_ANALYSIS), "analysis");
}

// ---- the executable links no plugin ----------------------------------------------------------

TEST(Executable, LinksNoPlugin) {
  const std::string cmd = std::string("ldd '") + WETBED_EXE + "' 2>&1";
  FILE *p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  ASSERT_EQ(::pclose(p), 0) << out;
  EXPECT_NE(out.find("libwetbed.so"), std::string::npos) << "the kernel library is linked:\n" << out;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    // the build's plugin folder, not any path containing "plugins/" (a checkout may be in one)
    EXPECT_EQ(line.find(WETBED_TEST_PLUGIN_DIR), std::string::npos) << line;
    EXPECT_EQ(line.find("libwetbed_contact"), std::string::npos) << line;
    EXPECT_EQ(line.find("libwetbed_analysis"), std::string::npos) << line;
    EXPECT_EQ(line.find("libwetbed_"), std::string::npos) << line;
  }
}

}  // namespace
