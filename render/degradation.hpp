#pragma once
// Lab-camera degradations applied to rendered frames (docs/rendering.md):
// motion blur (sub-frames accumulated over the exposure), exposure gain and
// white balance, sensor noise, and compression (the video codec's quality).
// Off by default: a frame is then the ideal rendering.
#include <array>
#include <cstdint>
#include <string>

#include "media/image.hpp"

namespace millsim::render {

struct Degradation {
  double blur_s = 0;         // exposure time in s; 0 = an instant
  int blur_subframes = 9;    // odd, so that the middle one falls on the frame time
  double gain = 1;           // exposure: pixel values scaled, then clipped
  std::array<double, 3> white_balance{1, 1, 1};  // per-channel gains (r, g, b)
  double noise = 0;          // sensor noise, standard deviation in 8-bit levels
  int crf = 18;              // video quality (x264 CRF): 18 near-lossless, 30+ visibly blocky
  std::uint64_t seed = 1;    // noise stream; frame k uses its own sub-stream
  bool any() const;
};

// "--degrade" list: comma-separated names, each with an optional "=value":
//   blur[=S]            exposure time, s (default 1/60)
//   exposure[=G]        gain (default 0.7: under-exposed, as in a dim mill)
//   white[=R:G:B]       channel gains (default 1.08:1:0.88, a warm cast)
//   noise[=SIGMA]       levels (default 4)
//   compress[=CRF]      video CRF (default 32)
//   shadows             accepted for the wording; shadows are always drawn
// "none" or "" = no degradation. Throws InputError naming the bad item.
Degradation parse_degradations(const std::string& spec);

// Gain, white balance and noise, in place, in that order (the sensor sees the
// blurred image; noise is added after the gain, as read noise is).
void apply_sensor(tracker::Image& img, const Degradation& d, int frame);

}  // namespace millsim::render
