#pragma once
// Start state of a contiguous range of bodies taken from a file instead of the
// placement lattice: the charge from charge.start_file, or every body from
// `millsim run --restart RUN.h5` (docs/scene-format.md, Starting from a file).
#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace millsim {

struct StartState {
  std::string source;        // the file as the user sees it, first word of every message about it
  bool csv = true;           // CSV entries are "row k" (from 1, after the header); run-file entries "body k" (from 0)
  int first = 0;             // body index of entry 0
  std::vector<Vec3> x;       // m, centre of mass, world
  std::vector<Vec3> v, w;    // m/s and rad/s, world; empty: at rest
  std::vector<Quat> q;       // body frame (the inertia's frame) -> world, as /bodies/orientation; empty: as placed
  double overlap_max = 0.05; // CSV: refused beyond this fraction of the smaller radius (charge.start_overlap_max)

  bool empty() const { return x.empty(); }
  std::size_t size() const { return x.size(); }
  bool covers(int body) const { return body >= first && body < first + static_cast<int>(x.size()); }
  std::string where(std::size_t k) const {
    return source + (csv ? ": row " + std::to_string(k + 1) : ": body " + std::to_string(first + static_cast<int>(k)));
  }
};

}  // namespace millsim
