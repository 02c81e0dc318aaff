#pragma once
// Sidecar text files are written under PATH.part and renamed when complete, so
// a reader never sees half a file.
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace millsim::render {

inline void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".part";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw InputError(path + ": cannot write");
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw InputError(path + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace millsim::render
