#include "geometry/stl_writer.hpp"

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace millsim {
namespace {

// Byte-by-byte little-endian output keeps the file identical on any host.
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void put_vec(std::string& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) put_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v[i])));
}

std::string header(const std::string& solid_name) {
  // A header starting with "solid" makes some readers take the file for ASCII STL.
  std::string h = "millsim binary STL: " + solid_name;
  h.resize(80, ' ');
  return h;
}

}  // namespace

void write_stl(const TriangleMesh& mesh, const std::string& path, const std::string& solid_name) {
  if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error(path + ": too many triangles for STL");
  std::string out = header(solid_name);
  out.reserve(84 + 50 * mesh.triangles.size());
  put_u32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    put_vec(out, mesh.normal(t));
    for (int c = 0; c < 3; ++c) put_vec(out, mesh.vertices[mesh.triangles[t][c]]);
    out.append(2, '\0');  // attribute byte count, unused
  }

  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot open " + tmp + " for writing");
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    f.close();
    if (!f) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot rename " + tmp + ": " + ec.message());
  }
}

}  // namespace millsim
