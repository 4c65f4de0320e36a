#pragma once
// A fresh temporary folder per test, removed afterwards.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace gprmap::testing {

inline std::filesystem::path freshTempFolder(const std::string& tag) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string("gprmap_") + tag + "_" + (info ? info->name() : "x") + "_" +
                           std::to_string(::getpid());
  const auto folder = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace gprmap::testing
