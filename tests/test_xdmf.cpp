// The .xmf beside a run opens in ParaView's "XDMF Reader" (vtkXdmfReader from
// Debian's python3-paraview, through tests/read_xdmf.py) and
// shows the numbers of the HDF5 file: the bodies' count and positions at a
// chosen time, and the mill parts turned by the mill angle. No reader is a
// failure, not a skip: scripts/setup.sh installs it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5file.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

namespace fs = std::filesystem;

struct Block {
  double time = 0;
  std::size_t points = 0;
  std::vector<double> point;                            // the chosen point's x, y, z
  std::map<std::string, std::vector<double>> arrays;    // its point data
};

// reader ("xdmf2") -> block name -> block, at one time step.
struct Reading {
  int rc = -1;
  std::string text;
  std::map<std::string, std::map<std::string, Block>> blocks;
  std::map<std::string, std::size_t> steps;
};

Reading read_xdmf(const std::string& xmf, std::size_t time_index, std::size_t point_index) {
  const std::string cmd = "/usr/bin/python3 " + std::string(MILLSIM_SOURCE_DIR) + "/tests/read_xdmf.py " + xmf + " " +
                          std::to_string(time_index) + " " + std::to_string(point_index) + " 2>&1";
  Reading r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.text += buf;
  r.rc = WEXITSTATUS(::pclose(p));
  std::istringstream lines(r.text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    std::string reader, name, word;
    in >> reader >> name;
    if (name == "steps") {
      in >> r.steps[reader];
      continue;
    }
    Block b;
    while (in >> word) {
      if (word == "time") in >> b.time;
      if (word == "points") in >> b.points;
      if (word == "point") b.point.resize(3), in >> b.point[0] >> b.point[1] >> b.point[2];
      if (word == "array") {
        std::string array;
        std::size_t n = 0;
        in >> array >> n;
        std::vector<double> v(n);
        for (double& x : v) in >> x;
        b.arrays[array] = v;
      }
    }
    r.blocks[reader][name] = b;
  }
  return r;
}

int millsim(const std::string& args) {
  return WEXITSTATUS(std::system((std::string(MILLSIM_BINARY) + " " + args + " > /dev/null 2>&1").c_str()));
}

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
// A short ramp, so the mill has turned visibly (0.04 rad) by the checked sample.
const std::string kShort = " --duration 0.06 --set simulation.settle_time=0.02 --set drive.ramp_time=0.05 --quiet";

TEST(Xdmf, RunWritesAnXmfThatParaViewReadsWithTheRunsNumbers) {
  TempDir dir;
  ASSERT_EQ(millsim("run " + kScene + kShort + " --out " + dir / "run.h5"), 0);
  ASSERT_TRUE(fs::exists(dir / "run.xmf"));
  const io::H5Reader h(dir / "run.h5");
  const std::vector<double> x = h.read("/bodies/position"), v = h.read("/bodies/velocity"),
                            t = h.read("/bodies/time"), angle = h.read("/mill/angle"),
                            radius = h.read("/bodies/radius");
  const std::size_t n = h.read("/bodies/radius").size(), k = 5, i = 38;  // the last body: disk_2
  ASSERT_EQ(n, 39u);
  ASSERT_EQ(t.size(), 6u);  // dt rounds the 100 Hz output step to 10.12 ms
  ASSERT_GT(angle[k], 0.01);
  const Reading r = read_xdmf(dir / "run.xmf", k, i);
  ASSERT_EQ(r.rc, 0) << r.text;
  for (const std::string reader : {"xdmf2"}) {
    SCOPED_TRACE(reader);
    EXPECT_EQ(r.steps.at(reader), t.size());
    const Block& b = r.blocks.at(reader).at("bodies");
    EXPECT_NEAR(b.time, t[k], 1e-12);
    EXPECT_EQ(b.points, n);
    ASSERT_EQ(b.point.size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.point[c], x[(k * n + i) * 3 + c], 1e-12);
    ASSERT_EQ(b.arrays.count("velocity"), 1u) << r.text;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.arrays.at("velocity")[c], v[(k * n + i) * 3 + c], 1e-12);
    EXPECT_EQ(b.arrays.at("orientation").size(), 4u);
    EXPECT_NEAR(b.arrays.at("radius").at(0), radius[i], 1e-12);
    EXPECT_EQ(b.arrays.at("instrumented").at(0), 1.0);
    // The shell's vertex i, stored in the mill frame, is shown turned by the mill angle.
    const std::vector<double> mv = h.read("/mill/parts_mesh/shell/vertices");
    const Block& shell = r.blocks.at(reader).at("shell");
    EXPECT_EQ(shell.points, mv.size() / 3);
    ASSERT_EQ(shell.point.size(), 3u);
    const double c = std::cos(angle[k]), s = std::sin(angle[k]);
    EXPECT_NEAR(shell.point[0], c * mv[3 * i] - s * mv[3 * i + 1], 1e-9);
    EXPECT_NEAR(shell.point[1], s * mv[3 * i] + c * mv[3 * i + 1], 1e-9);
    EXPECT_NEAR(shell.point[2], mv[3 * i + 2], 1e-12);
    EXPECT_EQ(r.blocks.at(reader).count("back") + r.blocks.at(reader).count("front"), 2u);
  }
}

TEST(Xdmf, ExportOfAFloat32RunAndOfAChargeNoneRun) {
  TempDir dir;
  ASSERT_EQ(millsim("run " + kScene + kShort + " --set output.precision='\"float32\"' --out " + dir / "f32.h5"), 0);
  ASSERT_EQ(millsim("export-xdmf " + dir / "f32.h5" + " --out " + dir / "other.xmf"), 0);
  {
    const io::H5Reader h(dir / "f32.h5");
    ASSERT_EQ(h.number_type("/bodies/position").bytes, 4u);
    const std::vector<double> x = h.read("/bodies/position");
    const std::size_t n = 39, k = 3, i = 7;
    const Reading r = read_xdmf(dir / "other.xmf", k, i);
    ASSERT_EQ(r.rc, 0) << r.text;
    for (const std::string reader : {"xdmf2"}) {
      const Block& b = r.blocks.at(reader).at("bodies");
      EXPECT_EQ(b.points, n) << reader;
      ASSERT_EQ(b.point.size(), 3u) << reader;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(b.point[c], x[(k * n + i) * 3 + c]) << reader;  // float, exactly
    }
  }
  // Without the charge series only the instrumented bodies are shown, each
  // from its own 1000 Hz series at its sample nearest each output time.
  ASSERT_EQ(millsim("run " + kScene + kShort + " --set output.charge='\"none\"' --out " + dir / "none.h5"), 0);
  const io::H5Reader h(dir / "none.h5");
  const std::vector<double> p1 = h.read("/instrumented/disk_1/position"), t = h.read("/time"),
                            t1 = h.read("/instrumented/disk_1/time");
  const std::size_t k = 4;
  std::size_t j = 0;
  for (std::size_t q = 0; q < t1.size(); ++q)
    if (std::abs(t1[q] - t[k]) < std::abs(t1[j] - t[k])) j = q;
  ASSERT_LT(std::abs(t1[j] - t[k]), 1e-4);
  ASSERT_GT(j, 30u);
  const Reading r = read_xdmf(dir / "none.xmf", k, 0);
  ASSERT_EQ(r.rc, 0) << r.text;
  for (const std::string reader : {"xdmf2"}) {
    SCOPED_TRACE(reader);
    EXPECT_EQ(r.blocks.at(reader).count("bodies"), 0u);
    const Block& b = r.blocks.at(reader).at("disk_1");
    EXPECT_EQ(b.points, 1u);
    EXPECT_NEAR(b.time, t[k], 1e-12);
    ASSERT_EQ(b.point.size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.point[c], p1[j * 3 + c], 1e-12);
    EXPECT_EQ(r.blocks.at(reader).at("disk_2").points, 1u);
  }
}

TEST(Xdmf, ExportOfAMissingOrForeignFileFailsWithOneLine) {
  TempDir dir;
  EXPECT_NE(millsim("export-xdmf " + dir / "absent.h5"), 0);
  EXPECT_FALSE(fs::exists(dir / "absent.xmf"));
  {
    io::H5Writer w(dir / "foreign.h5");
    w.write("/x", {1.0}, {1});
  }
  const std::string err = dir / "err.txt";
  EXPECT_EQ(WEXITSTATUS(std::system((std::string(MILLSIM_BINARY) + " export-xdmf " + dir / "foreign.h5" + " 2> " + err).c_str())), 2);
  EXPECT_NE(read_text(err).find("foreign.h5: not a millsim run file (no /time)"), std::string::npos) << read_text(err);
  EXPECT_FALSE(fs::exists(dir / "foreign.xmf"));
}

}  // namespace
}  // namespace millsim::test
