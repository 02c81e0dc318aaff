#pragma once
// Scene file (TOML) -> compiled MillModel. The file format is in docs/scene-format.md.
#include <string>
#include <vector>

#include "model/model.hpp"

namespace millsim {

// Reads the scene, applies the "key=value" overrides, loads the mesh files,
// checks every key (unknown keys are errors) and compiles the model.
// Throws InputError with one line naming the file (or --set) and the key.
MillModel load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from TOML text; mesh paths are relative to base_dir.
MillModel load_scene_text(const std::string& text, const std::string& source_name, const std::string& base_dir,
                          const std::vector<std::string>& overrides = {});

}  // namespace millsim
