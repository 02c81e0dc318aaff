#pragma once
// What the fuzz targets share: a per-process scratch folder (in /dev/shm when it
// exists, so the file writes of every unit stay in memory) and writing bytes to a file.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace millsim::fuzz {

// Created once per process, emptied by the caller as it needs; removed at exit.
inline const std::filesystem::path& scratch_dir(const std::string& tag) {
  static const std::filesystem::path dir = [&] {
    std::error_code ec;
    std::filesystem::path base = "/dev/shm";
    if (!std::filesystem::is_directory(base, ec)) base = std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("millsim-fuzz-" + tag + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d, ec);
    std::filesystem::create_directories(d);
    static struct Remover {
      std::filesystem::path p;
      ~Remover() {
        std::error_code e;
        std::filesystem::remove_all(p, e);
      }
    } remover{d};
    return d;
  }();
  return dir;
}

inline void write_bytes(const std::filesystem::path& p, const char* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

// With MILLSIM_FUZZ_PRINT set, each refusal's message goes to stderr (to read what a
// corpus input does: `MILLSIM_FUZZ_PRINT=1 fuzz_replay_scene FILE`).
inline void note(const char* what) {
  static const bool print = std::getenv("MILLSIM_FUZZ_PRINT") != nullptr;
  if (print) std::fprintf(stderr, "refused: %s\n", what);
}

}  // namespace millsim::fuzz
