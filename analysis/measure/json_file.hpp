#pragma once
// JSON results are written whole or not at all (io::write_text_atomically).
#include <string>

#include <nlohmann/json.hpp>

#include "io/atomic_text.hpp"

namespace millsim::measure {

inline void write_json(const std::string& path, const nlohmann::json& j) { io::write_text_atomically(path, j.dump(2) + "\n"); }

}  // namespace millsim::measure
