#pragma once
// One 8-bit RGB frame, rows top to bottom, 3 bytes a pixel. Kept a plain struct
// so the future FFmpeg source and the renderer can fill it without conversions.
#include <cstdint>
#include <vector>

namespace millsim::tracker {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // size 3 * width * height

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(3) * w * h, 0) {}
  std::uint8_t* at(int x, int y) { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
  const std::uint8_t* at(int x, int y) const { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
};

}  // namespace millsim::tracker
