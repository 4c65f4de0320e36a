#pragma once
// Temporary folders for tests, removed when the test process exits (set GPRMAP_KEEP_TEST_FILES
// to keep them for a look).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace gprmap::testing {

/// The folders this process made; its destructor (at exit) removes them.
class TempFolderRegistry {
 public:
  static TempFolderRegistry& instance() {
    static TempFolderRegistry registry;
    return registry;
  }
  void add(const std::filesystem::path& folder) {
    std::lock_guard<std::mutex> lock(mutex_);
    folders_.push_back(folder);
  }
  ~TempFolderRegistry() {
    if (std::getenv("GPRMAP_KEEP_TEST_FILES")) return;
    std::error_code ec;
    for (const auto& f : folders_) std::filesystem::remove_all(f, ec);
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> folders_;
};

/// `temp/name_PID`, created if missing and removed at exit; shared by the process's tests (for
/// fixtures simulated once per process).
inline std::filesystem::path processTempFolder(const std::string& name) {
  const auto folder =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  TempFolderRegistry::instance().add(folder);
  return folder;
}

/// An empty folder for the current test, named after it; removed at exit.
inline std::filesystem::path freshTempFolder(const std::string& tag) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string("gprmap_") + tag + "_" + (info ? info->name() : "x");
  const auto folder = processTempFolder(name);
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace gprmap::testing
