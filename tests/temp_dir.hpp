#pragma once
// A fresh folder under the system temp dir for one test, removed afterwards.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace millsim::test {

struct TempDir {
  std::filesystem::path path;
  // tag "" = the running test's name; the pid keeps parallel ctest runs apart.
  explicit TempDir(const std::string& tag = "") {
    const std::string name = tag.empty() ? ::testing::UnitTest::GetInstance()->current_test_info()->name() : tag;
    path = std::filesystem::temp_directory_path() / ("millsim-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace millsim::test
