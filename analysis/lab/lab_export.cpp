#include "lab/lab_export.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace millsim::lab {
namespace fs = std::filesystem;

namespace {

// %.17g: doubles survive the round trip exactly.
void write3(const fs::path& p, const char* header, const measure::TimeSeries3& s, int width) {
  std::FILE* f = std::fopen(p.c_str(), "w");
  if (!f) throw std::runtime_error(p.string() + ": cannot write");
  std::fprintf(f, "%s\n", header);
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    std::fprintf(f, "%.17g", s.t[k]);
    for (int j = 0; j < width; ++j) std::fprintf(f, ",%.17g", s.v[k][j]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

}  // namespace

void export_lab(const measure::BodySeries& b, const std::string& folder, const ExportOptions& opt) {
  if (opt.gyro_range_known && !b.gyro_range)
    throw InputError(b.source + ": --gyro-range-known: the run's gyro has no range (instrumented.gyro.saturate is off)");
  const fs::path tmp = folder + ".tmp-" + std::to_string(::getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  {
    std::FILE* f = std::fopen((tmp / "meta.toml").c_str(), "w");
    if (!f) throw std::runtime_error((tmp / "meta.toml").string() + ": cannot write");
    std::fprintf(f, "# exported by millsim from %s\nbody = \"%s\"\nmass = %.17g\ninertia = [", b.source.c_str(),
                 b.body.c_str(), b.mass);
    for (int r = 0; r < 3; ++r)
      std::fprintf(f, "%s[%.17g, %.17g, %.17g]", r ? ", " : "", b.inertia(r, 0), b.inertia(r, 1), b.inertia(r, 2));
    std::fprintf(f, "]\nmill_radius = %.17g\nmill_speed_percent = %.17g\nlifters = %d\ncamera_rate = %.17g\n",
                 b.mill_radius, b.mill_speed_percent, b.lifters, b.camera_rate);
    if (opt.gyro_range_known) std::fprintf(f, "gyro_range = %.17g\n", *b.gyro_range);
    if (b.accel_1 && b.accel_offsets) {
      const auto& o = *b.accel_offsets;
      std::fprintf(f, "accel_offsets = [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g]]\n", o[0].x(), o[0].y(), o[0].z(),
                   o[1].x(), o[1].y(), o[1].z());
    }
    std::fclose(f);
  }
  write3(tmp / "gyro.csv", "t,wx,wy,wz", b.gyro, 3);
  write3(tmp / "track.csv", "t,x,y", b.track, 2);
  if (b.accel_1 && b.accel_2) {
    std::FILE* f = std::fopen((tmp / "accel.csv").c_str(), "w");
    std::fprintf(f, "t,ax1,ay1,az1,ax2,ay2,az2\n");
    for (std::size_t k = 0; k < b.accel_1->t.size(); ++k) {
      const Vec3 &a = b.accel_1->v[k], &c = b.accel_2->v[k];
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", b.accel_1->t[k], a.x(), a.y(), a.z(), c.x(), c.y(),
                   c.z());
    }
    std::fclose(f);
  }
  if (b.temperature && b.temperature_t) {
    std::FILE* f = std::fopen((tmp / "temperature.csv").c_str(), "w");
    std::fprintf(f, "t,T\n");
    for (std::size_t k = 0; k < b.temperature->size(); ++k)
      std::fprintf(f, "%.17g,%.17g\n", (*b.temperature_t)[k], (*b.temperature)[k]);
    std::fclose(f);
  }
  if (b.drive_torque) {
    const measure::DriveTorque& d = *b.drive_torque;
    std::FILE* f = std::fopen((tmp / "torque.csv").c_str(), "w");
    if (!f) throw std::runtime_error((tmp / "torque.csv").string() + ": cannot write");
    std::fprintf(f, "t,torque");
    for (const auto& p : d.part_names) std::fprintf(f, ",torque_%s", p.c_str());
    std::fprintf(f, "\n");
    for (std::size_t k = 0; k < d.t.size(); ++k) {
      std::fprintf(f, "%.17g,%.17g", d.t[k], d.torque[k]);
      for (const auto& p : d.part_torque) std::fprintf(f, ",%.17g", p[k]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  fs::remove_all(folder);
  fs::rename(tmp, folder);
}

void keep_from(measure::BodySeries& b, double from) {
  auto cut3 = [&](measure::TimeSeries3& s) {
    std::size_t k = 0;
    while (k < s.t.size() && s.t[k] < from) ++k;
    s.t.erase(s.t.begin(), s.t.begin() + static_cast<long>(k));
    s.v.erase(s.v.begin(), s.v.begin() + static_cast<long>(k));
  };
  cut3(b.gyro);
  if (b.gyro_truth) cut3(*b.gyro_truth);
  cut3(b.track);
  if (b.accel_1) cut3(*b.accel_1);
  if (b.accel_2) cut3(*b.accel_2);
  if (b.temperature_t && b.temperature) {
    std::size_t k = 0;
    while (k < b.temperature_t->size() && (*b.temperature_t)[k] < from) ++k;
    b.temperature_t->erase(b.temperature_t->begin(), b.temperature_t->begin() + static_cast<long>(k));
    b.temperature->erase(b.temperature->begin(), b.temperature->begin() + static_cast<long>(k));
  }
  if (b.drive_torque) {
    auto& d = *b.drive_torque;
    std::size_t k = 0;
    while (k < d.t.size() && d.t[k] < from) ++k;
    d.t.erase(d.t.begin(), d.t.begin() + static_cast<long>(k));
    d.torque.erase(d.torque.begin(), d.torque.begin() + static_cast<long>(k));
    for (auto& p : d.part_torque) p.erase(p.begin(), p.begin() + static_cast<long>(k));
  }
}


}  // namespace millsim::lab
