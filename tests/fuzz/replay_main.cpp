// A main() for the fuzz targets without libFuzzer (g++ builds, CI; docs/fuzzing.md):
// feeds every file of the given folders (recursively, in name order) and every given
// file to LLVMFuzzerTestOneInput once. Exits 1 when an input throws (the targets catch
// only millsim::InputError) or takes longer than --max-seconds (default 10, the
// fuzzers' -timeout), naming the file; a crash ends the process as it would anyway.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  double max_seconds = 10;
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--max-seconds=", 0) == 0) {
      max_seconds = std::atof(a.c_str() + 14);
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(a))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else if (fs::is_regular_file(a, ec)) {
      inputs.push_back(a);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or folder\n", a.c_str());
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "usage: %s [--max-seconds=S] FOLDER_OR_FILE... (no inputs given or found)\n", argv[0]);
    return 2;
  }
  std::sort(inputs.begin(), inputs.end());

  int failed = 0;
  double slowest = 0, total = 0;
  std::string slowest_name;
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto t0 = std::chrono::steady_clock::now();
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "replay: %s: uncaught exception: %s\n", p.c_str(), e.what());
      ++failed;
    } catch (...) {
      std::fprintf(stderr, "replay: %s: uncaught exception of unknown type\n", p.c_str());
      ++failed;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total += s;
    if (s > slowest) slowest = s, slowest_name = p.filename().string();
    if (s > max_seconds) {
      std::fprintf(stderr, "replay: %s: took %.1f s (more than %.0f s: a hang)\n", p.c_str(), s, max_seconds);
      ++failed;
    }
  }
  std::printf("replay: %zu inputs in %.2f s (slowest %.3f s, %s); %d failed\n", inputs.size(), total, slowest,
              slowest_name.c_str(), failed);
  return failed ? 1 : 0;
}
