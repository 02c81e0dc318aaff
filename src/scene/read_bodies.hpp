#pragma once
// The scene's bodies: the charge's template and count, the instrumented bodies and
// their instruments, as load_scene reads them (docs/scene-format.md).
#include <filesystem>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "scene/table_reader.hpp"

namespace millsim {

// The scene's materials in the order they are first named (mill parts, charge,
// instrumented bodies): a material's index is its place here.
struct Materials {
  std::vector<std::string> names;
  int index(const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    names.push_back(n);
    return static_cast<int>(names.size()) - 1;
  }
};

// [charge]: the template body, repeated count times (or as many as fill_fraction
// asks for), its placement and start file. Nothing if the table names no body.
void read_charge(const TableReader& charge, MillModel& m, Materials& mats, const std::filesystem::path& base,
                 const std::string& source);

// Every [[instrumented]] body and its instruments, appended after the charge.
void read_instrumented(const TableReader& top, MillModel& m, Materials& mats, const std::filesystem::path& base,
                       const std::string& source);

}  // namespace millsim
