// core: folder outputs written whole (StagedFolder), temporary folders of a job's own, and the
// interruption request that unwinds long work.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/progress.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/temporary_folder.h"

namespace gprmap {
namespace {
namespace fs = std::filesystem;

/// Names in `dir`, hidden ones included.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class StagedFolderTest : public ::testing::Test {
 protected:
  void SetUp() override { root_ = std::make_unique<TemporaryFolder>("gprmap_staged_test_"); }
  fs::path root() const { return root_->path(); }
  std::unique_ptr<TemporaryFolder> root_;
};

TEST_F(StagedFolderTest, TheTargetAppearsOnlyOnCommit) {
  const fs::path target = root() / "survey";
  {
    StagedFolder staged(target, "manifest.json");
    std::ofstream(staged.path() / "line_000.out") << "data";
    EXPECT_FALSE(fs::exists(target));
    staged.commit();
  }
  EXPECT_EQ(entries(root()), std::vector<std::string>{"survey"});
  EXPECT_EQ(entries(target), std::vector<std::string>{"line_000.out"});
}

// Work that does not stop after an interruption is ended by the watchdog, which first removes its
// unfinished outputs: a staged folder and the temporary file of an atomic write, not the files
// already committed (a death test: the watchdog ends the forked child, not this process).
TEST(InterruptWatchdog, EndsStuckWorkAndRemovesItsUnfinishedOutputs) {
  const fs::path dir =
      fs::temp_directory_path() / ("gprmap_watchdog_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "earlier.txt") << "kept";
  EXPECT_EXIT(
      {
        StagedFolder staged(dir / "survey", "manifest.json");
        std::ofstream(staged.path() / "line_000.out") << "half";
        AtomicFile pending(dir / "tileset.json");
        std::ofstream(pending.tempPath()) << "half";
        AtomicFile done(dir / "done.json");  // committed, still in scope: it stays
        std::ofstream(done.tempPath()) << "whole";
        done.commit();
        requestInterrupt(15);
        startInterruptWatchdog(0.0);
        std::this_thread::sleep_for(std::chrono::seconds(30));  // work that does not stop
      },
      ::testing::ExitedWithCode(143), "unfinished outputs removed");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"done.json", "earlier.txt"}));
  fs::remove_all(dir);
}

TEST_F(StagedFolderTest, AFailureLeavesNothing) {
  const fs::path target = root() / "survey";
  try {
    StagedFolder staged(target, "manifest.json");
    std::ofstream(staged.path() / "line_000.out") << "half";
    throw IoError("the work failed");
  } catch (const IoError&) {
  }
  EXPECT_TRUE(entries(root()).empty());
}

TEST_F(StagedFolderTest, ReplacesAnEarlierOutputWholeButRefusesOtherFolders) {
  const fs::path target = root() / "survey";
  fs::create_directories(target);
  std::ofstream(target / "manifest.json") << "{}";
  std::ofstream(target / "line_003.out") << "stale";
  {
    StagedFolder staged(target, "manifest.json");
    std::ofstream(staged.path() / "manifest.json") << "{\"lines\": []}";
    staged.commit();
  }
  EXPECT_EQ(entries(target), std::vector<std::string>{"manifest.json"});  // no stale line
  EXPECT_EQ(entries(root()), std::vector<std::string>{"survey"});         // nothing set aside

  const fs::path other = root() / "photos";
  fs::create_directories(other);
  std::ofstream(other / "holiday.jpg") << "x";
  EXPECT_THROW(StagedFolder(other, "manifest.json"), IoError);
  EXPECT_THROW(StagedFolder(other / "holiday.jpg", "manifest.json"), IoError);  // a file
  EXPECT_EQ(entries(other), std::vector<std::string>{"holiday.jpg"});
  fs::create_directories(root() / "empty");
  EXPECT_NO_THROW(StagedFolder(root() / "empty", "manifest.json"));
}

TEST_F(StagedFolderTest, AnotherJobsOutputThatAppearedMeanwhileIsNotReplaced) {
  const fs::path target = root() / "store";
  StagedFolder staged(target, "");
  std::ofstream(staged.path() / "tileset.json") << "mine";
  fs::create_directories(target);  // another run made the store while this one worked
  std::ofstream(target / "tileset.json") << "theirs";
  EXPECT_THROW(staged.commit(), IoError);
  std::ifstream in(target / "tileset.json");
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "theirs");
}

TEST_F(StagedFolderTest, NamesOfOneFolderAndLinksLeadToTheSameTarget) {
  fs::create_directories(root() / "a");
  EXPECT_EQ(StagedFolder(root() / "out" / ".", "m").target(), root() / "out");
  EXPECT_EQ(StagedFolder(root() / "a" / ".." / "out" / "", "m").target(), root() / "out");
  EXPECT_THROW(StagedFolder("/", "m"), IoError);
  fs::create_directory_symlink(root() / "a", root() / "link");
  {
    StagedFolder staged(root() / "link", "m");
    EXPECT_EQ(staged.target(), root() / "a");
    std::ofstream(staged.path() / "m") << "x";
    staged.commit();
  }
  EXPECT_TRUE(fs::is_symlink(root() / "link"));
  EXPECT_TRUE(fs::exists(root() / "a" / "m"));
}

TEST_F(StagedFolderTest, WriteCommitsTheWorkOrNamesTheTargetInItsError) {
  const fs::path target = root() / "export";
  StagedFolder(target, "index.json").write([](const fs::path& folder) {
    std::ofstream(folder / "index.json") << "{}";
  });
  EXPECT_TRUE(fs::exists(target / "index.json"));
  fs::path staging;
  try {
    StagedFolder(target, "index.json").write([&](const fs::path& folder) {
      staging = folder;
      throw FormatError(folder.string() + "/tile_3.drc: cannot write");
    });
    FAIL() << "the work's error was swallowed";
  } catch (const FormatError& e) {  // the kind kept, the staging folder's name gone
    EXPECT_EQ(std::string(e.what()), (target / "tile_3.drc").string() + ": cannot write");
  }
  EXPECT_FALSE(staging.empty());
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(entries(root()), std::vector<std::string>{"export"});  // the earlier output intact
  EXPECT_TRUE(fs::exists(target / "index.json"));
}

TEST(WorkFolder, IsTheGivenFolderOrATemporaryOneRemovedAfter) {
  TemporaryFolder given("gprmap_work_test_");
  {
    const WorkFolder kept(given.path(), "gprmap_work_test_");
    EXPECT_EQ(kept.path(), given.path());
  }
  EXPECT_TRUE(fs::is_directory(given.path()));
  fs::path temporary;
  {
    const WorkFolder own("", "gprmap_work_test_");
    temporary = own.path();
    EXPECT_TRUE(fs::is_directory(temporary));
    EXPECT_NE(temporary, given.path());
  }
  EXPECT_FALSE(fs::exists(temporary));
}

TEST(TemporaryFolder, IsUniqueAndRemovedWithItsContent) {
  fs::path kept;
  {
    TemporaryFolder a("gprmap_tmp_test_"), b("gprmap_tmp_test_");
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(fs::is_directory(a.path()));
    std::ofstream(a.path() / "x") << "y";
    kept = a.path();
  }
  EXPECT_FALSE(fs::exists(kept));
}

TEST(Interrupt, CancelsProgressAndTokensOnceRequested) {
  CancellationToken token;
  Progress p("work", 10, {}, &token);
  EXPECT_NO_THROW(p.advance());
  EXPECT_NO_THROW(throwIfInterrupted("work"));
  EXPECT_EQ(interruptExitCode(), 130);
  requestInterrupt(15);  // this test's own process: gtest_discover_tests runs each test alone
  EXPECT_TRUE(token.cancelled());
  EXPECT_EQ(interruptExitCode(), 143);
  EXPECT_THROW(p.advance(), CancelledError);
  try {
    throwIfInterrupted("run");
    FAIL() << "no CancelledError";
  } catch (const CancelledError& e) {
    EXPECT_STREQ(e.what(), "run: interrupted");
  }
}

}  // namespace
}  // namespace gprmap
