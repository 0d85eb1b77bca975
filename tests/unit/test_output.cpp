// The run's output folder: atomic writes, refusal to clobber an earlier run, failures
// with clear messages, path escapes, and appended files published at flush/finalize.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/output.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using wetbed::OutputDir;
using wetbed::OutputError;

namespace {

std::string slurp(const fs::path &p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file below `dir`, relative, sorted; not the folder's lock and manifest
// (.wetbed.lock, .wetbed.files).
std::vector<std::string> listing(const fs::path &dir) {
  std::vector<std::string> out;
  for (const auto &e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().rfind(".wetbed.", 0) != 0)
      out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

class OutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ =
        fs::temp_directory_path() / ("wetbed_test_output_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

template <class F>
std::string error_of(F &&f) {
  try {
    f();
  } catch (const OutputError &e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_F(OutputTest, AtomicWriteLeavesOnlyTheFile) {
  const fs::path file = root_ / "a.txt";
  fs::create_directories(root_);
  const std::string big(3 << 20, 'x');  // larger than any single write() chunk
  wetbed::write_file_atomic(file.string(), big);
  EXPECT_EQ(slurp(file), big);
  wetbed::write_file_atomic(file.string(), "second");  // replaces, not appends
  EXPECT_EQ(slurp(file), "second");
  EXPECT_EQ(listing(root_), std::vector<std::string>{"a.txt"});
}

TEST_F(OutputTest, AtomicWriteFailureNamesPathAndLeavesNothing) {
  fs::create_directories(root_);
  std::ofstream(root_ / "plain") << "a regular file";
  const std::string target = (root_ / "plain" / "sub.txt").string();
  const std::string msg = error_of([&] { wetbed::write_file_atomic(target, "data"); });
  EXPECT_NE(msg.find(target), std::string::npos) << msg;
  EXPECT_NE(msg.find("Not a directory"), std::string::npos) << msg;
  EXPECT_EQ(listing(root_), std::vector<std::string>{"plain"});
}

TEST_F(OutputTest, CreatesFolderWithParentsAndIsAbsolute) {
  const fs::path dir = root_ / "x" / "y" / "run";
  OutputDir out(dir.string(), false);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::path(out.path()).is_absolute());
  EXPECT_EQ(fs::path(out.path()), fs::absolute(dir).lexically_normal());
  EXPECT_STREQ(out.host()->output_dir, out.path().c_str());
  // the writability probe is gone
  EXPECT_TRUE(listing(dir).empty());
}

TEST_F(OutputTest, RefusesAnEarlierRunUnlessOverwrite) {
  for (const char *marker : {"summary.json", "resolved.json"}) {
    fs::remove_all(root_);
    {
      OutputDir first(root_.string(), false);
      first.write(marker, "{}");
    }
    const std::string msg = error_of([&] { OutputDir again(root_.string(), false); });
    EXPECT_NE(msg.find("--overwrite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--out"), std::string::npos) << msg;
    EXPECT_NE(msg.find(marker), std::string::npos) << msg;
    EXPECT_TRUE(fs::exists(root_ / marker));  // a refusal touches nothing

    OutputDir over(root_.string(), true);
    EXPECT_TRUE(fs::exists(root_ / marker));  // nothing changes before the run starts
    over.commit();
    // the old run's marker is gone as the run starts: a half-finished new run cannot pass for it
    EXPECT_FALSE(fs::exists(root_ / marker));
    over.write(marker, "{\"new\":1}");
    EXPECT_EQ(slurp(root_ / marker), "{\"new\":1}");
  }
}

// One run per folder: a second OutputDir on it is refused while the first exists (a lock
// on its own open file, so even within one process), naming the folder and the PID.
TEST_F(OutputTest, SecondRunInALockedFolderIsRefusedNamingThePid) {
  auto first = std::make_unique<OutputDir>(root_.string(), false);
  first->write("a.txt", "1");
  const std::string msg = error_of([&] { OutputDir second(root_.string(), true); });
  EXPECT_NE(msg.find(root_.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("in use"), std::string::npos) << msg;
  EXPECT_NE(msg.find("PID " + std::to_string(::getpid())), std::string::npos) << msg;
  EXPECT_EQ(slurp(root_ / "a.txt"), "1");
  first.reset();  // released: the lock file is gone and the folder free again
  EXPECT_FALSE(fs::exists(root_ / ".wetbed.lock"));
  OutputDir again(root_.string(), true);
}

// A folder that never saw its run start (the start-up checks refused it) is as it was:
// one created for the run is removed again, an existing one keeps only its files.
TEST_F(OutputTest, FolderOfARunThatNeverStartedIsLeftAsItWas) {
  { OutputDir out((root_ / "a" / "b").string(), false); }
  EXPECT_FALSE(fs::exists(root_));
  fs::create_directories(root_);
  std::ofstream(root_ / "notes.txt") << "user file";
  std::ofstream(root_ / "summary.json") << "{}";
  { OutputDir out(root_.string(), true); }
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"notes.txt", "summary.json"}));
  EXPECT_FALSE(fs::exists(root_ / ".wetbed.lock"));
}

// --overwrite removes every file of the earlier run, subfolders and checkpoints too, and
// nothing else (its manifest lists what it wrote).
TEST_F(OutputTest, OverwriteRemovesEveryFileOfTheEarlierRunAndNothingElse) {
  fs::create_directories(root_);
  std::ofstream(root_ / "notes.txt") << "user file";
  {
    OutputDir out(root_.string(), false);
    out.write("vtk/deep/p.vtp", "abc");
    out.append("e.csv", "old\n");
    out.write("summary.json", "{}");
  }  // e.csv.partial stays (never finalized)
  fs::create_directories(root_ / "checkpoints");
  std::ofstream(root_ / "checkpoints" / "ckpt_000000009999.wbck") << "old";
  {
    OutputDir out(root_.string(), true);
    out.write("new.txt", "n");
  }
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"new.txt", "notes.txt"}));
  EXPECT_FALSE(fs::exists(root_ / "vtk"));
  EXPECT_FALSE(fs::exists(root_ / "checkpoints"));
}

// Links planted in the folder are replaced, never written through; a folder on the way
// that is a link is refused.
TEST_F(OutputTest, WritesNeverFollowAPlantedLink) {
  fs::create_directories(root_ / "elsewhere");
  std::ofstream(root_ / "victim") << "precious";
  fs::create_directories(root_ / "run");
  fs::create_symlink(root_ / "victim", root_ / "run" / "e.csv.partial");
  fs::create_symlink(root_ / "victim", root_ / "run" / "w.txt");
  fs::create_symlink(root_ / "elsewhere", root_ / "run" / "sub");
  {
    OutputDir out((root_ / "run").string(), false);
    out.append("e.csv", "row\n");
    out.write("w.txt", "new");
    const std::string msg = error_of([&] { out.write("sub/x.txt", "x"); });
    EXPECT_NE(msg.find("symbolic link"), std::string::npos) << msg;
    out.finalize();
  }
  EXPECT_EQ(slurp(root_ / "victim"), "precious");
  EXPECT_TRUE(fs::is_empty(root_ / "elsewhere"));
  EXPECT_EQ(slurp(root_ / "run" / "e.csv"), "row\n");
  EXPECT_FALSE(fs::is_symlink(root_ / "run" / "w.txt"));
  EXPECT_EQ(slurp(root_ / "run" / "w.txt"), "new");
}

TEST_F(OutputTest, ExistingFolderWithoutAnEarlierRunIsAccepted) {
  fs::create_directories(root_);
  std::ofstream(root_ / "notes.txt") << "user file";
  OutputDir out(root_.string(), false);
  EXPECT_EQ(slurp(root_ / "notes.txt"), "user file");
}

TEST_F(OutputTest, UnwritableLocationsFailClearly) {
  // Tests may run as root, where chmod 0555 does not stop writes: a path below a regular
  // file fails for everyone, and /proc refuses new files for root too.
  fs::create_directories(root_);
  std::ofstream(root_ / "somefile") << "x";
  std::string msg = error_of([&] { OutputDir out((root_ / "somefile" / "sub").string(), false); });
  EXPECT_NE(msg.find("somefile"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot create output folder"), std::string::npos) << msg;

  msg = error_of([&] { OutputDir out((root_ / "somefile").string(), false); });
  EXPECT_NE(msg.find("is not a folder"), std::string::npos) << msg;

  msg = error_of([&] { OutputDir out("/proc/self", false); });
  EXPECT_NE(msg.find("not writable"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/proc/self"), std::string::npos) << msg;
}

TEST_F(OutputTest, RejectsPathsOutsideTheFolder) {
  OutputDir out(root_.string(), false);
  for (const char *bad : {"/etc/passwd", "../escape.txt", "a/../../escape.txt", "sub/..", ""}) {
    const std::string msg = error_of([&] { out.write(bad, "x"); });
    EXPECT_FALSE(msg.empty()) << "accepted " << bad;
    EXPECT_FALSE(error_of([&] { out.append(bad, "x"); }).empty()) << "accepted " << bad;
  }
  EXPECT_FALSE(fs::exists(root_.parent_path() / "escape.txt"));
  EXPECT_TRUE(listing(root_).empty());
}

TEST_F(OutputTest, WriteCreatesSubFolders) {
  OutputDir out(root_.string(), false);
  out.write("vtk/deep/p.vtp", "abc");
  out.write("./top.txt", "t");
  EXPECT_EQ(slurp(root_ / "vtk" / "deep" / "p.vtp"), "abc");
  EXPECT_EQ(slurp(root_ / "top.txt"), "t");
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"top.txt", "vtk/deep/p.vtp"}));
}

TEST_F(OutputTest, AppendedFileIsPublishedAtFlushAndFinalize) {
  OutputDir out(root_.string(), false);
  std::string expected;
  // More than the internal buffer, so some bytes reach the partial file before flush.
  for (int k = 0; k < 5000; ++k) {
    const std::string row = std::to_string(k) + ",0.123456789012345678,abc\n";
    out.append("series/e.csv", row);
    expected += row;
  }
  // not yet published: only the partial file exists
  EXPECT_FALSE(fs::exists(root_ / "series" / "e.csv"));
  EXPECT_TRUE(fs::exists(root_ / "series" / "e.csv.partial"));

  out.flush();
  EXPECT_EQ(slurp(root_ / "series" / "e.csv"), expected);

  out.append("series/e.csv", "tail\n");
  expected += "tail\n";
  // between flushes the published file keeps the complete earlier prefix
  EXPECT_EQ(slurp(root_ / "series" / "e.csv"), expected.substr(0, expected.size() - 5));

  out.append("other.csv", "h\n");
  out.finalize();
  EXPECT_EQ(slurp(root_ / "series" / "e.csv"), expected);
  EXPECT_EQ(slurp(root_ / "other.csv"), "h\n");
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"other.csv", "series/e.csv"}));
  EXPECT_NE(error_of([&] { out.append("other.csv", "late\n"); }).find("finalized"), std::string::npos);
  out.finalize();  // idempotent
  EXPECT_EQ(slurp(root_ / "other.csv"), "h\n");
}

TEST_F(OutputTest, UnfinalizedRunPublishesItsPrefixAndKeepsThePartialMark) {
  {
    OutputDir out(root_.string(), false);
    out.append("e.csv", "a\n");
    out.append("e.csv", "b\n");
  }  // destroyed without finalize(), as when an error unwinds the run
  EXPECT_EQ(slurp(root_ / "e.csv"), "a\nb\n");
  EXPECT_TRUE(fs::exists(root_ / "e.csv.partial"));
}

TEST_F(OutputTest, OverwrittenRunDoesNotKeepOldSeries) {
  {
    OutputDir out(root_.string(), false);
    out.append("e.csv", "old\n");
    out.finalize();
    out.write("summary.json", "{}");
  }
  OutputDir out(root_.string(), true);
  out.append("e.csv", "new\n");
  EXPECT_FALSE(fs::exists(root_ / "e.csv"));  // the old complete file is gone at once
  out.finalize();
  EXPECT_EQ(slurp(root_ / "e.csv"), "new\n");
}

TEST_F(OutputTest, HostCallbacksRouteAndReportErrorsWithoutThrowing) {
  OutputDir out(root_.string(), false);
  const wb_host *h = out.host();
  wb_error err{};
  ASSERT_EQ(h->write_file(h->ctx, "w/one.txt", "hello", 5, &err), 0) << err.message;
  EXPECT_EQ(slurp(root_ / "w" / "one.txt"), "hello");
  ASSERT_EQ(h->append_file(h->ctx, "s.csv", "1\n", 2, &err), 0) << err.message;
  ASSERT_EQ(h->append_file(h->ctx, "s.csv", "2\n", 2, &err), 0) << err.message;
  out.flush();
  EXPECT_EQ(slurp(root_ / "s.csv"), "1\n2\n");

  err = wb_error{};
  EXPECT_NE(h->write_file(h->ctx, "../x", "x", 1, &err), 0);
  EXPECT_NE(std::string(err.message).find(".."), std::string::npos) << err.message;
  err = wb_error{};
  EXPECT_NE(h->append_file(h->ctx, "/abs", "x", 1, &err), 0);
  EXPECT_NE(std::string(err.message).find("absolute"), std::string::npos) << err.message;
  err = wb_error{};
  EXPECT_NE(h->write_file(h->ctx, nullptr, "x", 1, &err), 0);
  EXPECT_NE(err.message[0], '\0');
  h->log(h->ctx, WB_LOG_INFO, "host log from the output test");
  h->log(h->ctx, 99, nullptr);  // unknown level, null text: logged, no crash
}

TEST(NullHost, LogsButRefusesFiles) {
  const wb_host *h = wetbed::null_host();
  ASSERT_NE(h, nullptr);
  EXPECT_STREQ(h->output_dir, "");
  h->log(h->ctx, WB_LOG_WARN, "null host log");
  wb_error err{};
  EXPECT_NE(h->write_file(h->ctx, "a.txt", "x", 1, &err), 0);
  EXPECT_NE(std::string(err.message).find("no output folder in this context"), std::string::npos);
  err = wb_error{};
  EXPECT_NE(h->append_file(h->ctx, "a.csv", "x", 1, &err), 0);
  EXPECT_NE(std::string(err.message).find("no output folder in this context"), std::string::npos);
}
