#include "media/png_io.hpp"

#include <png.h>

#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace millsim::tracker {

Image read_png(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file + ": no such file");
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, file.c_str()))
    throw InputError(file + ": not a readable PNG (" + pi.message + ")");
  // Read as RGBA and drop alpha ourselves: asking libpng for RGB would composite
  // transparent pixels onto a background colour and change marker colours.
  pi.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, rgba.data(), 0, nullptr)) {
    const std::string msg = pi.message;
    png_image_free(&pi);
    throw InputError(file + ": not a readable PNG (" + msg + ")");
  }
  Image img(static_cast<int>(pi.width), static_cast<int>(pi.height));
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  for (std::size_t i = 0; i < n; ++i) std::memcpy(&img.rgb[3 * i], &rgba[4 * i], 3);
  return img;
}

void write_png(const Image& img, const std::string& file) {
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != static_cast<std::size_t>(3) * img.width * img.height)
    throw InputError(file + ": cannot write an empty or inconsistent image");
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  pi.width = static_cast<png_uint_32>(img.width);
  pi.height = static_cast<png_uint_32>(img.height);
  pi.format = PNG_FORMAT_RGB;
  // Fast filtering and compression: frames are written at the camera rate, and
  // the default settings cost more than drawing the frame.
  pi.flags = PNG_IMAGE_FLAG_FAST;
  if (!png_image_write_to_file(&pi, file.c_str(), 0, img.rgb.data(), 0, nullptr))
    throw InputError(file + ": cannot write PNG (" + pi.message + ")");
}

}  // namespace millsim::tracker
