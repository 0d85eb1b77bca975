// A plugin is code that runs with the user's rights. The folders a scene (or the scene in
// a checkpoint) names in plugins.search_paths are opened only with --allow-scene-plugins
// (the library's initialisers never run otherwise), what they load is reported in the
// log and in resolved.json, and a model of theirs never replaces a built-in one silently
// (plugins.override_builtin). A file too large to be a plugin is refused by its size.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char *kScene = "configs/verify/normal_collision.json";

std::string scene_path() { return (fs::path(WETBED_SOURCE_DIR) / kScene).string(); }

std::string folder_set(const std::string &dir) { return "plugins.search_paths=[\"" + dir + "\"]"; }

std::vector<std::string> with_sets(std::vector<std::string> args, const std::vector<std::string> &sets) {
  for (const auto &s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

bool contains(const std::string &text, const std::string &what) {
  return text.find(what) != std::string::npos;
}

std::string read(const fs::path &p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

// Without consent the folder is not even opened: its initialiser (which leaves a marker
// file) never runs, and check and run refuse, naming the key and the flag.
TEST(ScenePlugins, AFolderOfTheSceneIsNotOpenedWithoutConsent) {
  const fs::path dir = wbtest::fresh_dir("scene_plugins_refused");
  fs::create_directories(dir);
  const fs::path marker = dir / "initialiser_ran";
  const std::string env = "WBT_MARKER_FILE=" + wbtest::shell_quote(marker.string());
  for (const std::string cmd : {"check", "run"}) {
    std::vector<std::string> args{cmd, scene_path()};
    if (cmd == "run") args.insert(args.end(), {"--out", (dir / "out").string(), "--quiet"});
    const auto r = wbtest::run_wetbed(with_sets(args, {folder_set(WB_SCENE_FOLDER_DIR)}), env);
    EXPECT_EQ(r.exit_code, 2) << cmd << ":\n" << r.output;
    EXPECT_TRUE(contains(r.output, "plugins.search_paths[0]")) << r.output;
    EXPECT_TRUE(contains(r.output, "--allow-scene-plugins")) << r.output;
    EXPECT_FALSE(fs::exists(marker)) << cmd << " opened a scene's plugin folder without consent";
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// With consent the scene's model runs, and the run says where it came from: a warning
// in wetbed.log and "from_scene_folder" on its entry in resolved.json.
TEST(ScenePlugins, WithConsentTheFolderLoadsAndIsReported) {
  const fs::path dir = wbtest::fresh_dir("scene_plugins_allowed");
  fs::create_directories(dir);
  const fs::path marker = dir / "initialiser_ran";
  const std::string env = "WBT_MARKER_FILE=" + wbtest::shell_quote(marker.string());
  const auto r = wbtest::run_wetbed(
      with_sets({"run", scene_path(), "--out", (dir / "out").string(), "--quiet", "--allow-scene-plugins"},
                {folder_set(WB_SCENE_FOLDER_DIR), "time.end=1e-5",
                 "effects.contact.normal={\"model\":\"scene_folder_model\",\"k\":1000}"}),
      env);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(marker));
  EXPECT_TRUE(contains(read(dir / "out" / "wetbed.log"), "plugin code loaded from the scene's folder"))
      << read(dir / "out" / "wetbed.log");
  const json resolved = wbtest::read_json(dir / "out" / "resolved.json");
  bool flagged = false;
  for (const auto &m : resolved["models"])
    if (m["path"] == "effects.contact.normal") flagged = m.value("from_scene_folder", false);
  EXPECT_TRUE(flagged) << resolved["models"].dump(2);
}

// A scene's library defining a model of the build's plugins: an error naming the key
// that allows it; with plugins.override_builtin the scene's model is the one used.
TEST(ScenePlugins, AModelOfTheSceneNeverReplacesABuiltInSilently) {
  const std::string normal = "effects.contact.normal={\"model\":\"linear_spring_dashpot\",\"k\":1000}";
  const auto refused = wbtest::run_wetbed(with_sets({"check", scene_path(), "--allow-scene-plugins"},
                                                    {folder_set(WB_SHADOW_FOLDER_DIR), normal}));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_TRUE(contains(refused.output, "plugins.override_builtin")) << refused.output;
  EXPECT_TRUE(contains(refused.output, "linear_spring_dashpot")) << refused.output;
  const auto allowed = wbtest::run_wetbed(
      with_sets({"check", scene_path(), "--allow-scene-plugins", "--print"},
                {folder_set(WB_SHADOW_FOLDER_DIR), normal, "plugins.override_builtin=true"}));
  ASSERT_EQ(allowed.exit_code, 0) << allowed.output;
  EXPECT_TRUE(contains(allowed.output, "replaces the one of")) << allowed.output;
  EXPECT_TRUE(contains(allowed.output, "libwbt_shadow.so")) << allowed.output;
}

// The scene inside a checkpoint is as untrusted as a scene file: resuming a run whose
// scene named a plugin folder needs the consent again.
TEST(ScenePlugins, ResumingACheckpointWithAPluginFolderNeedsConsent) {
  const fs::path dir = wbtest::fresh_dir("scene_plugins_resume");
  const auto first = wbtest::run_wetbed(
      with_sets({"run", scene_path(), "--out", dir.string(), "--quiet", "--allow-scene-plugins"},
                {folder_set(WB_SCENE_FOLDER_DIR), "time.end=4e-4", "checkpoint={\"every\":2e-4}"}));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  fs::remove(dir / "summary.json");
  const auto refused = wbtest::run_wetbed({"run", "--resume", dir.string(), "--quiet"});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_TRUE(contains(refused.output, "plugins.search_paths[0]")) << refused.output;
  EXPECT_TRUE(contains(refused.output, "--allow-scene-plugins")) << refused.output;
}

// A 300 MiB file named .so is refused by its size, not read whole first.
TEST(ScenePlugins, AFileTooLargeToBeAPluginIsRefusedByItsSize) {
  const fs::path dir = wbtest::fresh_dir("plugin_too_large");
  fs::create_directories(dir);
  const fs::path big = dir / "libhuge.so";
  { std::ofstream(big) << "x"; }
  fs::resize_file(big, std::uintmax_t(300) << 20);  // sparse: no disk used
  const auto r = wbtest::run_wetbed({"plugins", "--path", dir.string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "libhuge.so")) << r.output;
  EXPECT_TRUE(contains(r.output, "larger than a plugin may be")) << r.output;
}
