// The [output] keys that make run files a sweep can afford (docs/output-format.md):
// float32 stores the float64 run rounded, charge_rate keeps every k-th charge
// sample, charge = "none" drops the per-body series and nothing else, and the
// readers name what a file lacks. Same scene and seed throughout, so the
// simulation itself is identical and every difference is the writer's.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dynamics/initial_state.hpp"
#include "io/h5file.hpp"
#include "io/run_writer.hpp"
#include "measure/charge_motion.hpp"
#include "measure/charge_series.hpp"
#include "render/frame_scene.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";

MillModel model(std::vector<std::string> sets) {
  sets.push_back("simulation.duration=0.1");
  sets.push_back("simulation.settle_time=0.02");
  return load_scene(kScene, sets);
}

void run_to(const std::string& out, const std::vector<std::string>& sets) {
  const MillModel m = model(sets);
  MillState s = initial_state(m);
  Workspace ws(m);
  io::RunWriter w(out, m);
  const RunResult r = run_simulation(m, s, ws, &w, RunControl{});
  w.finish(m, s, r);
}

// One run file per option, written once for the whole suite (each takes seconds).
class OutputOptions : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = new TempDir("output-options");
    run_to(*dir / "full.h5", {});
    run_to(*dir / "f32.h5", {"output.precision=\"float32\""});
    run_to(*dir / "rate.h5", {"output.charge_rate=25"});
    run_to(*dir / "none.h5", {"output.charge=\"none\""});
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  static std::string file(const std::string& name) { return *dir / name; }
  static TempDir* dir;
};
TempDir* OutputOptions::dir = nullptr;

const char* kBodySeries[] = {"/bodies/position", "/bodies/velocity", "/bodies/angular_velocity",
                             "/bodies/orientation"};

TEST_F(OutputOptions, Float32StoresTheFloat64RunRoundedToNearest) {
  const io::H5Reader full(file("full.h5")), f32(file("f32.h5"));
  for (const char* p : kBodySeries) {
    EXPECT_EQ(full.number_type(p).bytes, 8u) << p;
    EXPECT_EQ(f32.number_type(p).bytes, 4u) << p;
    const std::vector<double> a = full.read(p), b = f32.read(p);
    ASSERT_EQ(a.size(), b.size()) << p;
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.size(); ++i) same += b[i] == static_cast<double>(static_cast<float>(a[i]));
    EXPECT_EQ(same, a.size()) << p;
  }
  // The instrumented bodies' own series too, but not their clock.
  const std::string g = "/instrumented/" + full.read_strings("/bodies/name").back();
  EXPECT_EQ(f32.number_type(g + "/position").bytes, 4u);
  EXPECT_EQ(f32.number_type(g + "/angular_velocity_body").bytes, 4u);
  EXPECT_EQ(f32.number_type(g + "/time").bytes, 8u);
  EXPECT_EQ(f32.number_type("/energy/kinetic").bytes, 8u);
  EXPECT_EQ(full.read("/energy/kinetic"), f32.read("/energy/kinetic"));
  EXPECT_EQ(f32.attr_string("/", "precision"), "float32");
  EXPECT_LT(std::filesystem::file_size(file("f32.h5")), std::filesystem::file_size(file("full.h5")));
}

TEST_F(OutputOptions, ChargeRateKeepsEveryKthOutputSample) {
  const io::H5Reader full(file("full.h5")), low(file("rate.h5"));
  const std::vector<double> t = low.read("/time"), tb = low.read("/bodies/time");
  ASSERT_EQ(t.size(), 10u);  // 0.1 s at 100 Hz (10.12 ms: whole time steps), t = 0 included
  ASSERT_EQ(tb.size(), 3u);  // 25 Hz: output samples 0, 4, 8
  EXPECT_EQ(low.attr_int("/", "charge_stride"), 4);
  // The rate actually used: a quarter of the output rate that whole time steps give.
  EXPECT_DOUBLE_EQ(low.attr_double("/", "charge_rate"), low.attr_double("/", "output_rate") / 4);
  const std::size_t n = low.read_strings("/bodies/name").size();
  const std::vector<double> x = full.read("/bodies/position"), xl = low.read("/bodies/position");
  ASSERT_EQ(xl.size(), tb.size() * n * 3);
  for (std::size_t j = 0; j < tb.size(); ++j) {
    EXPECT_EQ(tb[j], t[4 * j]);
    for (std::size_t v = 0; v < n * 3; ++v) ASSERT_EQ(xl[j * n * 3 + v], x[4 * j * n * 3 + v]) << j << " " << v;
  }
  EXPECT_EQ(full.read("/mill/torque"), low.read("/mill/torque"));
  // The renderer pairs each body sample with the mill angle of its output sample.
  const render::RunData r = render::read_run(file("rate.h5"));
  const std::vector<double> angle = low.read("/mill/angle");
  ASSERT_EQ(r.samples(), 3u);
  EXPECT_EQ(r.mill_angle[2], angle[8]);
  EXPECT_EQ(r.time[1], t[4]);
}

TEST_F(OutputOptions, ChargeNoneDropsOnlyThePerBodySeries) {
  const io::H5Reader full(file("full.h5")), none(file("none.h5"));
  for (const char* p : kBodySeries) EXPECT_FALSE(none.has(p)) << p;
  EXPECT_FALSE(none.has("/bodies/time"));
  EXPECT_EQ(none.attr_string("/", "charge"), "none");
  for (const char* p : {"/time", "/energy/kinetic", "/energy/dissipated", "/mill/torque", "/contacts/count",
                        "/bodies/mass", "/bodies/radius"})
    EXPECT_EQ(full.read(p), none.read(p)) << p;
  const std::string g = "/instrumented/" + full.read_strings("/bodies/name").back();
  EXPECT_EQ(full.read(g + "/position"), none.read(g + "/position"));
  EXPECT_EQ(full.read(g + "/time"), none.read(g + "/time"));
  EXPECT_GT(none.read(g + "/time").size(), 90u);  // 1000 Hz
  const std::string gyro = "/instruments/" + full.read_strings("/bodies/name").back() + "/gyro/clean";
  EXPECT_EQ(full.read(gyro), none.read(gyro));
  EXPECT_LT(std::filesystem::file_size(file("none.h5")), std::filesystem::file_size(file("full.h5")));
}

TEST_F(OutputOptions, ReadersNameWhatAChargeNoneFileLacks) {
  const std::string render_error = error_of([] { render::read_run(file("none.h5")); });
  EXPECT_NE(render_error.find("none.h5: the run has no per-body series (written with output.charge = \"none\")"),
            std::string::npos)
      << render_error;
  const std::string motion_error = error_of([] { measure::charge_motion(file("none.h5"), 0.0); });
  EXPECT_NE(motion_error.find("output.charge = \"none\""), std::string::npos) << motion_error;
  // Float32 is read back as doubles: the same charge motion within float rounding.
  const measure::ChargeMotion a = measure::charge_motion(file("full.h5"), 0.0),
                              b = measure::charge_motion(file("f32.h5"), 0.0);
  EXPECT_EQ(a.samples, 10);
  EXPECT_EQ(b.samples, 10);
  EXPECT_EQ(measure::charge_motion(file("rate.h5"), 0.0).samples, 3);
  // A window's end is kept: fewer samples up to an earlier end.
  const int all = measure::charge_motion(file("full.h5"), 0.0).samples;
  const int half = measure::charge_motion(file("full.h5"), 0.0, 30, 0.5 * measure::read_charge_series(file("full.h5")).t.back()).samples;
  EXPECT_GT(half, 0);
  EXPECT_LT(half, all);
}

TEST_F(OutputOptions, BadValuesNameTheKey) {
  auto error = [](const std::string& set) { return error_of([&] { model({set}); }); };
  EXPECT_NE(error("output.charge=\"some\"").find("output.charge: must be \"full\" or \"none\""), std::string::npos);
  EXPECT_NE(error("output.precision=\"float16\"").find("output.precision: must be \"float64\" or \"float32\""),
            std::string::npos);
  EXPECT_NE(error("output.charge_rate=30").find("output.charge_rate: must be output.rate divided by a whole number"),
            std::string::npos)
      << error("output.charge_rate=30");
  EXPECT_NE(error("output.charge_rate=200").find("output.charge_rate"), std::string::npos);
  EXPECT_NE(error("output.charge_rate=-1").find("output.charge_rate"), std::string::npos);
  const std::string both = error_of([] { model({"output.charge=\"none\"", "output.charge_rate=50"}); });
  EXPECT_NE(both.find("output.charge_rate: has no effect with output.charge = \"none\""), std::string::npos) << both;
  EXPECT_EQ(model({"output.charge_rate=50"}).output.charge_rate, 50.0);
  EXPECT_EQ(model({}).output.charge_rate, 100.0);
}

// Chunk shape and filters, read with the HDF5 C API: the writer's claims, not its code.
TEST_F(OutputOptions, SeriesAreChunkedAndCompressed) {
  const hid_t f = H5Fopen(file("full.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  auto layout = [&](const std::string& path, std::vector<hsize_t>& chunk, std::vector<H5Z_filter_t>& filters) {
    const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    const hid_t p = H5Dget_create_plist(d);
    chunk.assign(H5Pget_chunk(p, 0, nullptr), 0);
    H5Pget_chunk(p, static_cast<int>(chunk.size()), chunk.data());
    filters.clear();
    for (int k = 0; k < H5Pget_nfilters(p); ++k) {
      unsigned flags = 0;
      std::size_t n = 0;
      filters.push_back(H5Pget_filter2(p, k, &flags, &n, nullptr, 0, nullptr, nullptr));
    }
    H5Pclose(p);
    H5Dclose(d);
  };
  std::vector<hsize_t> chunk;
  std::vector<H5Z_filter_t> filters;
  layout("/bodies/position", chunk, filters);
  EXPECT_EQ(chunk, (std::vector<hsize_t>{256, 39, 3}));  // 37 charge + 2 instrumented, whole rows
  EXPECT_EQ(filters, (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}));
  layout("/instrumented/disk_1/position", chunk, filters);
  EXPECT_EQ(chunk, (std::vector<hsize_t>{4096, 3}));
  EXPECT_EQ(filters, (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}));
  H5Fclose(f);
}

}  // namespace
}  // namespace millsim::test
