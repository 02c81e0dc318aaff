// Claims 9 and 10 through the real command line: the same scene, seed and thread
// count give bit-identical HDF5 files; bad input exits non-zero with one line
// naming the file and the key, and leaves no output behind; so does an interrupt.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/h5file.hpp"

namespace fs = std::filesystem;

namespace millsim::test {
namespace {

struct Result {
  int rc;
  std::string err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("millsim_cli_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream b;
    b << in.rdbuf();
    return b.str();
  }

  // The shipped scene with absolute mesh paths, so it can live in the temp dir.
  std::string scene(const std::string& name) const {
    std::string s = read(fs::path(MILLSIM_SOURCE_DIR) / "scenes" / name);
    const std::string from = "../assets/", to = std::string(MILLSIM_SOURCE_DIR) + "/assets/";
    for (std::size_t p; (p = s.find(from)) != std::string::npos;) s.replace(p, from.size(), to);
    return s;
  }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
  Result run(const std::string& args) const {
    const fs::path err = dir / "stderr.txt";
    const std::string cmd = std::string(MILLSIM_BINARY) + " run " + args + " > /dev/null 2> " + err.string();
    const int status = std::system(cmd.c_str());
    return Result{WEXITSTATUS(status), read(err)};
  }
  bool any_output() const {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind("out.h5", 0) == 0) return true;
    return false;
  }
  fs::path dir;
};

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST_F(Cli, SameSceneAndSeedGiveBitIdenticalFiles) {
  for (const std::string name : {"lab-3d.toml", "lab-2d.toml"}) {
    const fs::path sc = write(name, scene(name));
    const std::string common = sc.string() + " --duration 0.05 --set simulation.settle_time=0.05 --quiet --seed 7";
    ASSERT_EQ(run(common + " --out " + (dir / "a.h5").string()).rc, 0);
    ASSERT_EQ(run(common + " --out " + (dir / "b.h5").string()).rc, 0);
    io::H5Reader a((dir / "a.h5").string()), b((dir / "b.h5").string());
    const auto names = a.datasets();
    ASSERT_EQ(names, b.datasets());
    ASSERT_GE(names.size(), 20u);
    for (const auto& d : names) {
      const bool text = d == "/bodies/name" || d == "/bodies/shape" || d == "/bodies/material" || d == "/mill/parts";
      if (text)
        EXPECT_EQ(a.read_strings(d), b.read_strings(d)) << d;
      else
        EXPECT_TRUE(a.read(d) == b.read(d)) << d;  // bit for bit, not within a tolerance
    }
    EXPECT_EQ(read(dir / "a.h5"), read(dir / "b.h5")) << name << ": files differ byte for byte";
    // A different seed places the charge differently.
    ASSERT_EQ(run(sc.string() + " --duration 0.05 --set simulation.settle_time=0.05 --quiet --seed 8 --out " +
                  (dir / "c.h5").string()).rc, 0);
    if (name == "lab-3d.toml") {
      EXPECT_NE(io::H5Reader((dir / "c.h5").string()).read("/bodies/position"), a.read("/bodies/position"));
    }
    fs::remove(dir / "a.h5");
    fs::remove(dir / "b.h5");
    fs::remove(dir / "c.h5");
  }
}

struct BadCase {
  std::string what, from, to, key;
};

TEST_F(Cli, BadInputExitsNonZeroNamingFileAndKeyAndWritesNothing) {
  const std::string base = scene("lab-3d.toml");
  const std::vector<BadCase> cases = {
      {"unknown key", "[drive]\n", "[drive]\nspeeed = 3\n", "drive.speeed: unknown key"},
      {"wrong type", "mass = 0.0438", "mass = \"heavy\"", "charge.mass: must be a number"},
      {"zero mass", "mass = 0.0438", "mass = 0.0", "charge.mass: must be > 0"},
      {"negative stiffness", "kn = 1.0e4", "kn = -1.0e4", "interactions.0.kn: must be > 0"},
      {"friction out of range", "friction = 0.35", "friction = -0.2", "interactions.0.friction: must be in"},
      {"damping out of range", "damping_n = 0.4", "damping_n = 1.5", "interactions.0.damping_n: must be in"},
      {"missing mesh", "lab-mill-3d/shell.stl", "lab-mill-3d/nothing.stl", "mill.parts.0.mesh"},
      {"time step too large", "dt = 0.0 ", "dt = 0.002 ", "simulation.dt: 0.002 s exceeds t_c/10"},
      {"too much charge", "fill_fraction = 0.30", "fill_fraction = 0.58", "charge.count"},
      {"body larger than the mill", "diameter = 0.100", "diameter = 0.9", "instrumented.aluminium_ball"},
      {"unknown model", "torque = \"standard\"", "torque = \"magic\"", "contact.torque: unknown model 'magic'"},
  };
  for (const auto& c : cases) {
    const fs::path sc = write("bad.toml", replace(base, c.from, c.to));
    const Result r = run(sc.string() + " --duration 0.01 --quiet --out " + (dir / "out.h5").string());
    EXPECT_NE(r.rc, 0) << c.what;
    EXPECT_NE(r.err.find(sc.string()), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.what << ": one line: " << r.err;
    EXPECT_FALSE(any_output()) << c.what;
  }
  // A mesh whose faces point out of the mill.
  {
    std::string flipped = read(fs::path(MILLSIM_SOURCE_DIR) / "assets/lab-mill-3d/back.stl");
    // Binary STL: 80-byte header, count, then 50-byte facets; swap vertices 2 and 3 of each.
    for (std::size_t f = 84; f + 50 <= flipped.size(); f += 50) {
      std::string v2 = flipped.substr(f + 24, 12);
      flipped.replace(f + 24, 12, flipped.substr(f + 36, 12));
      flipped.replace(f + 36, 12, v2);
    }
    write("flipped.stl", flipped);
    const fs::path sc = write("bad.toml", replace(base, std::string(MILLSIM_SOURCE_DIR) + "/assets/lab-mill-3d/back.stl",
                                                  (dir / "flipped.stl").string()));
    const Result r = run(sc.string() + " --duration 0.01 --quiet --out " + (dir / "out.h5").string());
    EXPECT_NE(r.rc, 0);
    EXPECT_NE(r.err.find("mill.parts.1.mesh"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("face"), std::string::npos) << r.err;
    EXPECT_FALSE(any_output());
  }
  // Overrides are named as such.
  const fs::path sc = write("good.toml", base);
  Result r = run(sc.string() + " --set contact.torque=\"scaled\" --set contact.alpha=2 --duration 0.01 --quiet --out " + (dir / "out.h5").string());
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--set contact.alpha: must be in [0, 1]"), std::string::npos) << r.err;
  r = run(sc.string() + " --set charge.colour=1 --duration 0.01 --quiet --out " + (dir / "out.h5").string());
  EXPECT_NE(r.err.find("--set charge.colour: unknown key"), std::string::npos) << r.err;
  EXPECT_FALSE(any_output());
}

TEST_F(Cli, InterruptedRunLeavesNoFile) {
  const fs::path sc = write("s.toml", scene("lab-3d.toml"));
  // The signal goes once the run's temporary file exists: the handler is installed
  // before any file is opened, and a signal sent before it (a slow start under the
  // sanitizers on a loaded machine) would be ignored, as a background job's SIGINT is.
  const std::string out = (dir / "out.h5").string();
  const std::string cmd = std::string(MILLSIM_BINARY) + " run " + sc.string() + " --duration 100 --quiet --out " + out +
                          " & p=$!; i=0; while [ $i -lt 1200 ] && ! ls " + out +
                          ".tmp* >/dev/null 2>&1; do sleep 0.1; i=$((i+1)); done; kill -INT $p; wait $p; exit $?";
  const int status = std::system(("sh -c '" + cmd + "' 2> /dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(any_output());
}

}  // namespace
}  // namespace millsim::test
