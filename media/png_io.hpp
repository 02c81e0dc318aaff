#pragma once
// PNG frames through libpng's simplified API. Any PNG libpng reads (grey,
// palette, 16-bit, with alpha) comes back as RGB8; alpha is dropped, not
// composited, since a camera frame's alpha carries no meaning.
#include <string>

#include "media/image.hpp"

namespace millsim::tracker {

// Throws InputError "FILE: what" when the file is missing or not a readable PNG.
Image read_png(const std::string& file);
// Writes 8-bit RGB; throws InputError "FILE: what" on failure.
void write_png(const Image& img, const std::string& file);

}  // namespace millsim::tracker
