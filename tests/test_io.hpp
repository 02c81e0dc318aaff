#pragma once
// What tests that read and write files share: a fresh folder for one test,
// a file's text, and the message of the InputError a call throws.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "core/error.hpp"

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

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// The first file in d whose name starts with prefix ("" when none): what a refused run must not leave.
inline std::string left_with_prefix(const TempDir& d, const std::string& prefix) {
  for (const auto& e : std::filesystem::directory_iterator(d.path))
    if (e.path().filename().string().rfind(prefix, 0) == 0) return e.path().string();
  return "";
}

// `millsim ARGS` through the shell, its exit code, stdout and stderr (kept in d).
struct CliResult {
  int rc;
  std::string out, err;
};
inline CliResult run_millsim(const TempDir& d, const std::string& args) {
  const std::string cmd = std::string(MILLSIM_BINARY) + " " + args + " > " + d / "stdout.txt" + " 2> " + d / "stderr.txt";
  const int status = std::system(cmd.c_str());
  return CliResult{WEXITSTATUS(status), read_text(d / "stdout.txt"), read_text(d / "stderr.txt")};
}

}  // namespace millsim::test
