// Fuzz target: the lab importer (docs/lab-data-format.md): meta.toml and the CSV
// files of one lab folder, through import_lab, and the CSV reader alone (docs/fuzzing.md).
//
// Input: the files of the folder, each starting with a line "@@ NAME" (NAME of
// letters, digits, '.', '_' and '-', at most 40 characters: meta.toml, gyro.csv,
// track.csv, accel.csv, temperature.csv, torque.csv, or any other name, such as the
// look-alikes the importer refuses); what follows, up to the next such line, is the
// file's text. Text before the first "@@" line is ignored. The files are written to a
// per-process folder, emptied before every input.
//
// The only accepted failure is millsim::InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "lab/csv_table.hpp"
#include "lab/lab_import.hpp"

namespace {

bool good_name(std::string_view n) {
  if (n.empty() || n.size() > 40 || n == "." || n == "..") return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
          c == '-'))
      return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  std::map<std::string, std::string> files;
  std::string* cur = nullptr;
  for (std::size_t pos = 0; pos < in.size();) {
    const std::size_t nl = in.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? in.size() : nl + 1;
    const std::string_view line = in.substr(pos, end - pos);
    pos = end;
    if (line.substr(0, 3) == "@@ ") {
      std::string_view name = line.substr(3);
      while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.remove_suffix(1);
      cur = good_name(name) ? &(files[std::string(name)] = std::string()) : nullptr;
      continue;
    }
    if (cur) cur->append(line);
  }

  const fs::path& dir = millsim::fuzz::scratch_dir("lab");
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) fs::remove_all(e.path(), ec);
  for (const auto& [name, text] : files) millsim::fuzz::write_bytes(dir / name, text.data(), text.size());

  try {
    millsim::lab::import_lab(dir.string());
  } catch (const millsim::InputError& e) {
    millsim::fuzz::note(e.what());
  }
  // The reader alone, every header column (the importer always names its columns).
  if (files.count("gyro.csv")) {
    try {
      millsim::lab::read_csv((dir / "gyro.csv").string(), {});
    } catch (const millsim::InputError&) {
    }
  }
  return 0;
}
