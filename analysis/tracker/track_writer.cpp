#include "tracker/track_writer.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace millsim::tracker {
namespace {

// Shortest round-trip text, '.' whatever the locale (the importer insists).
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const fs::path dir = fs::path(path).parent_path();
  std::error_code dir_ec;
  if (!dir.empty() && !fs::is_directory(dir, dir_ec))
    throw InputError(path + ": cannot write: folder " + dir.string() + " does not exist");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write (" + tmp + " cannot be created)");
    out << text;
    out.flush();
    if (!out) throw InputError(path + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot replace (" + ec.message() + ")");
  }
}

}  // namespace

std::string status_path(const std::string& track_csv) {
  const fs::path p(track_csv);
  return (p.parent_path() / (p.stem().string() + "_status.csv")).string();
}

void write_track(const std::vector<FrameResult>& frames, const Calibration& cal, const std::string& track_csv) {
  std::string track = "t,x,y\n", status = "frame,t,u_px,v_px,status,edge\n";
  for (const FrameResult& f : frames) {
    const bool has = f.status == Status::found || f.status == Status::corrected;
    status += std::to_string(f.frame) + "," + num(f.t) + "," + (has ? num(f.u) : "") + "," + (has ? num(f.v) : "") +
              "," + status_name(f.status) + "," + (f.at_edge ? "1" : "0") + "\n";
    if (!has) continue;
    const double x = cal[0][0] * f.u + cal[0][1] * f.v + cal[0][2];
    const double y = cal[1][0] * f.u + cal[1][1] * f.v + cal[1][2];
    track += num(f.t) + "," + num(x) + "," + num(y) + "\n";
  }
  // Status first: a track.csv on disk then always has its sidecar.
  write_atomically(status_path(track_csv), status);
  write_atomically(track_csv, track);
}

}  // namespace millsim::tracker
