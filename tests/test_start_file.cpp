// Charge start positions from a file (charge.start_file, CSV or run file) and
// `millsim run --restart`: the file's numbers become the initial state exactly,
// and every kind of bad file is refused with one line naming the file and row.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "dynamics/initial_state.hpp"
#include "io/h5file.hpp"
#include "scene/load_scene.hpp"
#include "scene/start_file.hpp"
#include "test_io.hpp"

namespace fs = std::filesystem;

namespace millsim::test {
namespace {

// A mesh-free mill (radius 0.2 m, length 0.1 m) with 20 mm spheres and, when
// asked, one 40 mm instrumented ball that the placement must put clear of the bed.
std::string small_scene(int count, const std::string& start_file, bool instrumented = false,
                        const std::string& extra_charge = "") {
  std::ostringstream o;
  o << "[simulation]\nduration = 0.01\nsettle_time = 0.0\n"
    << "[mill]\nradius = 0.2\nlength = 0.1\n"
    << "[charge]\ndiameter = 0.02\nmass = 0.01\nmaterial = \"glass\"\ncount = " << count << "\n"
    << "start_file = \"" << start_file << "\"\n"
    << extra_charge
    << "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\nkn = 1e4\nkt = 1e4\ndamping_n = 0.3\nfriction = 0.3\n";
  if (instrumented)
    o << "[[instrumented]]\nname = \"probe\"\ndiameter = 0.04\nmass = 0.05\nmaterial = \"steel\"\n"
      << "[[interactions]]\nmaterials = [\"glass\", \"steel\"]\nkn = 1e4\nkt = 1e4\ndamping_n = 0.3\nfriction = 0.3\n";
  return o.str();
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

MillModel load_with(const TempDir& dir, int count, const std::string& csv, bool instrumented = false,
                    const std::string& extra_charge = "") {
  write_file(dir / "bed.csv", csv);
  return load_scene_text(small_scene(count, "bed.csv", instrumented, extra_charge), dir / "s.toml", dir.path.string());
}

// The error of loading the scene and building its initial state.
std::string refusal(const TempDir& dir, int count, const std::string& csv, const std::string& extra = "") {
  return error_of([&] { initial_state(load_with(dir, count, csv, false, extra)); });
}

TEST(StartFile, CsvPositionsAreTheInitialStateExactly) {
  TempDir dir;
  const MillModel m = load_with(dir, 3, "x,y,z\n0.0,-0.17,0.05\n0.025,-0.165,0.03\n-0.0311,-0.1601,0.0702\n", true);
  ASSERT_EQ(m.start.size(), 3u);
  const MillState s = initial_state(m);
  ASSERT_EQ(s.x.size(), 4u);
  EXPECT_EQ(s.x[0], Vec3(0.0, -0.17, 0.05));
  EXPECT_EQ(s.x[1], Vec3(0.025, -0.165, 0.03));
  EXPECT_EQ(s.x[2], Vec3(-0.0311, -0.1601, 0.0702));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.v[i], Vec3::Zero());
    EXPECT_EQ(s.w[i], Vec3::Zero());
  }
  // The probe is placed by the lattice around the given bed, not into it.
  for (int i = 0; i < 3; ++i) EXPECT_GT((s.x[3] - s.x[i]).norm(), 0.01 + 0.02) << i;
  EXPECT_DOUBLE_EQ(s.time, 0.0);
}

TEST(StartFile, VelocitiesSpinsAndAttitudesAreTakenInAnyColumnOrder) {
  TempDir dir;
  // Half a turn about z for body 2 as (qw, qx, qy, qz) = (0, 0, 0, 1).
  const MillModel m = load_with(dir, 2,
                                "wz,x,vx,y,wx,vy,z,wy,vz,qx,qw,qz,qy\r\n"
                                "3.5, 0.0,0.25,-0.17,1.5,-0.5,0.05,2.5,0.125,0,1,0,0\r\n"
                                "-7,0.03,-1,-0.16,0,0,0.06,0,2,0,0,1,0\r\n\r\n");
  const MillState s = initial_state(m);
  EXPECT_EQ(s.x[1], Vec3(0.03, -0.16, 0.06));
  EXPECT_EQ(s.v[0], Vec3(0.25, -0.5, 0.125));
  EXPECT_EQ(s.w[0], Vec3(1.5, 2.5, 3.5));
  EXPECT_EQ(s.v[1], Vec3(-1, 0, 2));
  EXPECT_EQ(s.w[1], Vec3(0, 0, -7));
  // The state holds the principal frame; the file gives the body frame.
  const Quat body = s.q[1] * Quat(m.bodies[1].R_bp).conjugate();
  EXPECT_NEAR(std::abs(body.w()), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(body.z()), 1.0, 1e-15);
  EXPECT_NEAR((body * Vec3::UnitX() - Vec3(-1, 0, 0)).norm(), 0.0, 1e-15);
}

TEST(StartFile, BadFilesAreRefusedNamingTheFileAndRow) {
  TempDir dir;
  const std::string f = dir / "bed.csv";
  const std::string ok = "0.0,-0.17,0.05\n";
  struct Case {
    int count;
    std::string csv, expect;
  };
  const Case cases[] = {
      {2, "x,y,z\n" + ok + "0.03,-0.16\n", f + ": row 2: 2 columns, the header has 3"},
      {2, "x,y,z\n" + ok + "0.03,-0.16,0.05,1\n", f + ": row 2: 4 columns, the header has 3"},
      {2, "x,y,z\n" + ok + "0.03,nan,0.05\n", f + ": row 2, column y: nan is not a finite number"},
      {2, "x,y,z\n" + ok + "0.03,-0.16,0.05x\n", f + ": row 2, column z: \"0.05x\" is not a number"},
      {2, "x,y,z\n" + ok + "0.03,,0.05\n", f + ": row 2, column y: \"\" is not a number"},
      {2, "x,y,z\n" + ok + "\n0.03,-0.16,0.05\n", f + ": row 2: 1 column, the header has 3"},
      // 0.191 from the axis + 0.01 radius is past 0.2 m + 5 % of the radius.
      {2, "x,y,z\n" + ok + "0.0,-0.191,0.05\n", f + ": row 2: body outside the mill: distance from the axis + radius = 0.201 m > mill.radius 0.2 m"},
      {2, "x,y,z\n" + ok + "0.05,-0.1,0.0991\n", f + ": row 2: body outside the mill: z from 0.0891 to 0.1091 m"},
      {2, "x,y,z\n" + ok + "0.0,-0.17,0.0395\n", f + ": rows 1 and 2: bodies overlap by 0.95 of the smaller radius (charge.start_overlap_max = 0.05)"},
      {3, "x,y,z\n" + ok + "0.03,-0.16,0.05\n", f + ": 2 rows, the charge has 3 bodies (charge.count)"},
      {2, "x,y\n0,0\n0,0\n", f + ": header: columns x,y,z are required"},
      {2, "x,y,z,vx\n0,0,0,0\n", f + ": header: the columns vx,vy,vz come together"},
      {2, "x,y,z,t\n0,0,0,0\n", f + ": header: unknown column \"t\""},
      {2, "x,y,z,qw,qx,qy,qz\n0,-0.17,0.05,1,0,0,0\n0.03,-0.16,0.05,0.5,0,0,0\n",
       f + ": row 2: orientation (qw, qx, qy, qz) has norm 0.5, must be 1"},
  };
  for (const Case& c : cases) {
    const std::string e = refusal(dir, c.count, c.csv);
    EXPECT_EQ(e.rfind(c.expect, 0), 0u) << "got: " << e << "\nwant: " << c.expect;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // The file is resolved against the scene's folder; a missing one names the key.
  EXPECT_EQ(error_of([&] { load_scene_text(small_scene(1, "none.csv"), "s.toml", dir.path.string()); }),
            "s.toml: charge.start_file: cannot open " + (dir / "none.csv"));
}

TEST(StartFile, OverlapLimitIsAFractionOfTheSmallerRadius) {
  TempDir dir;
  // Centres 0.0196 m apart: overlap 0.0004 m = 0.04 of the 0.01 m radius.
  const std::string csv = "x,y,z\n0.0,-0.17,0.05\n0.0,-0.17,0.0696\n";
  EXPECT_EQ(refusal(dir, 2, csv), "(no InputError)");
  EXPECT_EQ(refusal(dir, 2, csv, "start_overlap_max = 0.03\n").rfind(dir / "bed.csv" + ": rows 1 and 2: bodies overlap by 0.04 of the smaller radius (charge.start_overlap_max = 0.03)", 0),
            0u);
  // A bed pressed 4 % of a radius into the shell is a settled bed, not an error.
  EXPECT_EQ(refusal(dir, 1, "x,y,z\n0.0,-0.1904,0.05\n"), "(no InputError)");
}

// 20,000 touching balls on a square lattice with one pair pushed together where
// the grid's cells meet: found, named, and in far less time than N^2 pair tests.
TEST(StartFile, OverlapGridFindsThePairAmongTwentyThousandBodies) {
  TempDir dir;
  const double r = 0.002, pitch = 2 * r;  // touching, zero overlap
  std::ostringstream csv;
  csv << "x,y,z\n";
  csv.precision(17);
  int n = 0, row_a = 0, row_b = 0;
  for (int iz = 0; iz < 20; ++iz)
    for (int iy = 0; iy < 40; ++iy)
      for (int ix = 0; ix < 25; ++ix) {
        Vec3 p(-0.05 + ix * pitch, -0.15 + iy * pitch, 0.01 + iz * pitch);
        ++n;
        // Rows (ix, iy, iz) = (12, 20, 10) and (13, 20, 10), the second moved 0.3 r closer.
        if (ix == 12 && iy == 20 && iz == 10) row_a = n;
        if (ix == 13 && iy == 20 && iz == 10) {
          row_b = n;
          p.x() -= 0.3 * r;
        }
        csv << p.x() << "," << p.y() << "," << p.z() << "\n";
      }
  ASSERT_EQ(n, 20000);
  write_file(dir / "bed.csv", csv.str());
  std::string scene = small_scene(n, "bed.csv");
  scene.replace(scene.find("diameter = 0.02"), 15, "diameter = 0.004");
  const MillModel m = load_scene_text(scene, dir / "s.toml", dir.path.string());
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = error_of([&] { initial_state(m); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e, dir / "bed.csv" + ": rows " + std::to_string(row_a) + " and " + std::to_string(row_b) +
                   ": bodies overlap by 0.3 of the smaller radius (charge.start_overlap_max = 0.05)");
  EXPECT_LT(wall, 2.0) << "s for 20,000 bodies";
}

TEST(StartFile, CylindersAreCheckedAtTheirAttitude) {
  TempDir dir;
  const std::string cyl = "shape = \"cylinder\"\nlength = 0.06\n";
  // Along the axis (as placed) a 60 mm cylinder at z = 0.05 fits the 0.1 m mill; at
  // z = 0.025 it only fits lying across the axis (q = 1: body y is world y).
  EXPECT_EQ(refusal(dir, 1, "x,y,z\n0,-0.1,0.05\n", cyl), "(no InputError)");
  EXPECT_EQ(refusal(dir, 1, "x,y,z\n0,-0.1,0.025\n", cyl).rfind(dir / "bed.csv" + ": row 1: body outside the mill: z from -0.005 to 0.055 m", 0), 0u);
  EXPECT_EQ(refusal(dir, 1, "x,y,z,qw,qx,qy,qz\n0,-0.1,0.025,1,0,0,0\n", cyl),
            "(no InputError)");
  // Two parallel cylinders side by side at 19 mm centre distance overlap by 1 mm = 0.1 r.
  EXPECT_EQ(refusal(dir, 2, "x,y,z\n0,-0.1,0.05\n0.019,-0.1,0.05\n", cyl),
            dir / "bed.csv" + ": rows 1 and 2: bodies overlap by 0.1 of the smaller radius (charge.start_overlap_max = 0.05)");
  // Coaxial ones whose lengths meet overlap wholly; the closed form alone misses them.
  EXPECT_EQ(refusal(dir, 2, "x,y,z\n0,-0.1,0.035\n0,-0.1,0.065\n", cyl),
            dir / "bed.csv" + ": rows 1 and 2: bodies overlap by 2 of the smaller radius (charge.start_overlap_max = 0.05)");
}

// ---- Run files: charge.start_file = "RUN.h5" and millsim run --restart ----

struct Cmd {
  int rc;
  std::string err;
};

Cmd millsim_run(const TempDir& dir, const std::string& args) {
  const std::string err = dir / "stderr.txt";
  const std::string cmd = std::string(MILLSIM_BINARY) + " run " + args + " > /dev/null 2> " + err;
  const int status = std::system(cmd.c_str());
  return Cmd{WEXITSTATUS(status), read_text(err)};
}

// The shipped 3D lab scene with absolute mesh paths and a 3 % fill (about 150 balls).
std::string lab3d_scene(const TempDir& dir) {
  std::string s = read_text(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-3d.toml");
  const std::string from = "../assets/", to = std::string(MILLSIM_SOURCE_DIR) + "/assets/";
  for (std::size_t p; (p = s.find(from)) != std::string::npos;) s.replace(p, from.size(), to);
  write_file(dir / "lab.toml", s);
  return dir / "lab.toml";
}

// Doubles of the last (or first) sample of a [T, N, w] dataset.
std::vector<double> sample(const std::string& file, const std::string& name, bool last) {
  const io::H5Reader f(file);
  const auto d = f.dims(name);
  const std::vector<double> all = f.read(name);
  const std::size_t row = d[1] * d[2];
  const auto begin = all.begin() + static_cast<std::ptrdiff_t>(last ? (d[0] - 1) * row : 0);
  return std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(row));
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class StartFileRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = new TempDir("StartFileRun");
    scene = lab3d_scene(*dir);
    source = *dir / "source.h5";
    const Cmd c = millsim_run(*dir, scene + " --quiet --set charge.fill_fraction=0.03 --set simulation.settle_time=0.05"
                                           " --duration 0.05 --out " + source);
    ASSERT_EQ(c.rc, 0) << c.err;
  }
  static void TearDownTestSuite() { delete dir; }
  static MillModel model(const std::vector<std::string>& sets = {}) {
    std::vector<std::string> all = {"charge.fill_fraction=0.03"};
    all.insert(all.end(), sets.begin(), sets.end());
    return load_scene(scene, all);
  }
  static TempDir* dir;
  static std::string scene, source;
};
TempDir* StartFileRun::dir = nullptr;
std::string StartFileRun::scene, StartFileRun::source;

TEST_F(StartFileRun, RestartStateIsTheLastSampleBitForBit) {
  MillModel m = model();
  const RunStart r = restart_from(source, m);
  EXPECT_EQ(r.time, io::H5Reader(source).read("/time").back());
  EXPECT_NEAR(r.time, 0.05, 0.011);
  const MillState s = initial_state(m);
  std::vector<double> x, v, w;
  for (int i = 0; i < m.body_count(); ++i)
    for (int k = 0; k < 3; ++k) {
      x.push_back(s.x[i][k]);
      v.push_back(s.v[i][k]);
      w.push_back(s.w[i][k]);
    }
  EXPECT_TRUE(same_bits(x, sample(source, "/bodies/position", true)));
  EXPECT_TRUE(same_bits(v, sample(source, "/bodies/velocity", true)));
  EXPECT_TRUE(same_bits(w, sample(source, "/bodies/angular_velocity", true)));
  // Attitudes go through the principal frame and back: equal to rounding.
  const auto q = sample(source, "/bodies/orientation", true);
  double err = 0;
  for (int i = 0; i < m.body_count(); ++i) {
    const Quat b = s.q[i] * Quat(m.bodies[i].R_bp).conjugate();
    const Quat f(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
    err = std::max(err, std::min((b.coeffs() - f.coeffs()).norm(), (b.coeffs() + f.coeffs()).norm()));
  }
  EXPECT_LT(err, 1e-14);
}

TEST_F(StartFileRun, RunFileAsChargeStartFileGivesTheChargeOnly) {
  const MillModel m = model({"charge.start_file=\"" + source + "\""});
  ASSERT_EQ(static_cast<int>(m.start.size()), m.charge_count);
  const MillState s = initial_state(m);
  const auto x = sample(source, "/bodies/position", true);
  for (int i = 0; i < m.charge_count; ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(s.x[i][k], x[3 * i + k]) << i;
  // The instrumented ball is placed anew, clear of the bed.
  const int a = m.charge_count;
  for (int i = 0; i < m.charge_count; ++i)
    ASSERT_GT((s.x[a] - s.x[i]).norm(), m.bodies[a].radius + m.bodies[i].radius) << i;
}

TEST_F(StartFileRun, RunFileStartTakesNoCsvOverlapLimit) {
  const std::string e = error_of([&] {
    model({"charge.start_file=\"" + source + "\"", "charge.start_overlap_max=0.1"});
  });
  EXPECT_EQ(e, "--set charge.start_overlap_max: applies to CSV start files; a run file's overlaps are its run's contacts");
}

TEST_F(StartFileRun, RestartedRunStartsWhereTheSourceEnded) {
  const std::string out = *dir / "restarted.h5";
  const Cmd c = millsim_run(*dir, scene + " --set charge.fill_fraction=0.03 --set simulation.settle_time=0 --duration 0.02"
                                          " --restart " + source + " --out " + out);
  ASSERT_EQ(c.rc, 0) << c.err;
  EXPECT_NE(c.err.find("the mill angle restarts at 0"), std::string::npos) << c.err;
  EXPECT_TRUE(same_bits(sample(out, "/bodies/position", false), sample(source, "/bodies/position", true)));
  EXPECT_TRUE(same_bits(sample(out, "/bodies/velocity", false), sample(source, "/bodies/velocity", true)));
  const io::H5Reader f(out);
  EXPECT_EQ(f.read("/time").front(), 0.0);
  EXPECT_EQ(f.read("/mill/angle").front(), 0.0);
}

TEST_F(StartFileRun, RestartRefusesAnotherScenesBodies) {
  const std::string out = *dir / "refused.h5";
  auto refused = [&](const std::string& sets) {
    const Cmd c = millsim_run(*dir, scene + " --quiet --set charge.fill_fraction=0.03 " + sets + " --restart " + source +
                                        " --out " + out);
    EXPECT_NE(c.rc, 0);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(std::count(c.err.begin(), c.err.end(), '\n'), 1) << c.err;
    return c.err;
  };
  const int n = model().body_count(), more = model({"charge.fill_fraction=0.031"}).body_count();
  ASSERT_GT(more, n);
  EXPECT_NE(refused("--set charge.fill_fraction=0.031")
                .find(source + ": " + std::to_string(n) + " bodies, the scene has " + std::to_string(more)),
            std::string::npos);
  // 50.5 mm balls at the same fill make as many balls as 50.6 mm ones.
  ASSERT_EQ(model({"charge.diameter=0.0505"}).body_count(), n);
  EXPECT_NE(refused("--set charge.diameter=0.0505").find(source + ": body 0: a sphere of radius 0.0253 m, the scene's charge body 0 is a sphere of radius 0.02525 m"),
            std::string::npos);
  EXPECT_NE(refused("--set instrumented.0.diameter=0.09").find(source + ": body " + std::to_string(n - 1) +
                                                              ": a sphere of radius 0.05 m, the scene's instrumented.aluminium_ball is a sphere of radius 0.045 m"),
            std::string::npos);
  EXPECT_NE(refused("--set charge.start_file='\"" + source + "\"'").find("--restart " + source + ": the scene also gives charge.start_file"),
            std::string::npos);
  EXPECT_NE(refused("--set mill.radius=0.7").find(source + ": the run's mill is radius 0.762 m, length 0.3048 m; the scene's is radius 0.7 m"),
            std::string::npos);
}

TEST_F(StartFileRun, BadCsvStopsTheCommandWithOneLineAndNoFile) {
  write_file(*dir / "bad.csv", "x,y,z\n0,-0.17,0.05\n0,-0.17,nan\n");
  write_file(*dir / "bad.toml", small_scene(2, "bad.csv"));
  const std::string out = *dir / "bad.h5";
  const Cmd c = millsim_run(*dir, (*dir / "bad.toml") + " --quiet --out " + out);
  EXPECT_EQ(c.rc, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(c.err, "millsim: error: " + (*dir / "bad.csv") + ": row 2, column z: nan is not a finite number\n");
  // An error found when placing (outside the mill) names the file too, not the scene first.
  write_file(*dir / "bad.csv", "x,y,z\n0,-0.17,0.05\n0,-0.3,0.05\n");
  const Cmd d = millsim_run(*dir, (*dir / "bad.toml") + " --quiet --out " + out);
  EXPECT_EQ(d.rc, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(d.err.rfind("millsim: error: " + (*dir / "bad.csv") + ": row 2: body outside the mill", 0), 0u) << d.err;
}

}  // namespace
}  // namespace millsim::test
