#pragma once
// Text results (JSON, CSV, HTML, plans) are written whole or not at all: to PATH.tmp-PID,
// then renamed over PATH, so a reader never sees half a file and a failed write leaves none.
#include <string>

namespace millsim::io {

// Throws std::runtime_error "PATH: cannot write (why)" when the temporary cannot be written
// or renamed; the temporary is removed first.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace millsim::io
