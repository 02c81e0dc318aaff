#include "io/h5file.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using millsim::io::H5Reader;
using millsim::io::H5Writer;

namespace {

// Per-process names so parallel ctest runs do not share files.
class H5File : public ::testing::Test {
 protected:
  fs::path file(const std::string& name) {
    fs::path p = fs::temp_directory_path() /
                 ("millsim_h5_" + std::to_string(::getpid()) + "_" + name + ".h5");
    created_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const fs::path& p : created_) fs::remove(p);
  }

 private:
  std::vector<fs::path> created_;
};

std::vector<char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Exercises every kind of object, so any nondeterministic byte would show.
void write_sample(const fs::path& p) {
  H5Writer w(p.string());
  w.write("/bodies/mass", {1.5, 2.5, 3.5}, {3});
  w.write_strings("/bodies/names", {"ball", "liner", "lifter"});
  w.set_attr("/", "version", std::string("0.1.0"));
  w.set_attr("/bodies", "density", 7800.0);
  w.set_attr("/bodies/mass", "count", std::int64_t{3});
  auto& s = w.series("/frames/pos", {2, 3}, 16);
  double row[6];
  for (int r = 0; r < 100; ++r) {
    for (int k = 0; k < 6; ++k) row[k] = r * 0.25 + k;
    s.append(row);
  }
  w.close();
}

}  // namespace

TEST_F(H5File, FixedDatasetRoundTrip) {
  const fs::path p = file("fixed");
  std::vector<double> data(2 * 3 * 4);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = 0.1 * static_cast<double>(i) - 1.0;
  {
    H5Writer w(p.string());
    w.write("/a/b/c", data, {2, 3, 4});
    w.write("/scalar", {42.0}, {});
  }
  H5Reader r(p.string());
  EXPECT_EQ(r.dims("/a/b/c"), (std::vector<std::size_t>{2, 3, 4}));
  EXPECT_EQ(r.read("/a/b/c"), data);  // exact: float64 on both sides
  EXPECT_TRUE(r.dims("/scalar").empty());
  EXPECT_EQ(r.read("/scalar"), std::vector<double>{42.0});
}

TEST_F(H5File, WriteRejectsSizeMismatch) {
  H5Writer w(file("mismatch").string());
  EXPECT_THROW(w.write("/x", {1.0, 2.0}, {3}), std::invalid_argument);
}

TEST_F(H5File, SeriesSpanningManyChunksReadsBackExactly) {
  const fs::path p = file("series");
  constexpr std::size_t kRows = 1000;
  constexpr std::size_t kRow = 3 * 4;
  std::vector<double> expected;
  {
    H5Writer w(p.string());
    auto& s = w.series("/frames/state", {3, 4}, 64);  // 1000 rows = 15 full chunks + a partial one
    double row[kRow];
    for (std::size_t r = 0; r < kRows; ++r) {
      for (std::size_t k = 0; k < kRow; ++k) row[k] = static_cast<double>(r) + 0.001 * static_cast<double>(k);
      s.append(row);
      expected.insert(expected.end(), row, row + kRow);
    }
    EXPECT_EQ(s.rows(), kRows);
    w.close();
    EXPECT_EQ(s.rows(), kRows);  // handle outlives close
    EXPECT_THROW(s.append(row), std::logic_error);
  }
  H5Reader r(p.string());
  EXPECT_EQ(r.dims("/frames/state"), (std::vector<std::size_t>{kRows, 3, 4}));
  const std::vector<double> got = r.read("/frames/state");
  ASSERT_EQ(got.size(), kRows * kRow);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got[999 * kRow + 11], 999.011);
}

TEST_F(H5File, SeriesSurvivesWriterMoveAndEmptySeries) {
  const fs::path p = file("series_move");
  {
    H5Writer w(p.string());
    auto& s = w.series("/t", {});
    auto& empty = w.series("/empty", {5});
    H5Writer moved(std::move(w));
    for (int i = 0; i < 10; ++i) {
      const double v = i * 2.0;
      s.append(&v);
    }
    EXPECT_EQ(empty.rows(), 0u);
  }  // destructor flushes
  H5Reader r(p.string());
  EXPECT_EQ(r.dims("/t"), std::vector<std::size_t>{10});
  EXPECT_EQ(r.read("/t"), (std::vector<double>{0, 2, 4, 6, 8, 10, 12, 14, 16, 18}));
  EXPECT_EQ(r.dims("/empty"), (std::vector<std::size_t>{0, 5}));
  EXPECT_TRUE(r.read("/empty").empty());
}

TEST_F(H5File, StringsAndAttributesRoundTrip) {
  const fs::path p = file("strings");
  const std::vector<std::string> names{"steel ball", "", "liner \xC3\xA9", "x"};
  {
    H5Writer w(p.string());
    w.write_strings("/meta/names", names);
    w.write_strings("/meta/none", {});
    w.set_attr("/", "units", std::string("SI"));
    w.set_attr("/", "empty", std::string());
    w.set_attr("/", "dt", 1.25e-5);
    w.set_attr("/", "seed", std::int64_t{-9'007'199'254'740'993});  // not representable as double
    w.set_attr("/meta/names", "kind", std::string("material"));
    w.set_attr("/new/group", "rpm", 42.0);  // creates the groups
    w.set_attr("/", "dt", 2.5e-5);          // replaces
  }
  H5Reader r(p.string());
  EXPECT_EQ(r.read_strings("/meta/names"), names);
  EXPECT_TRUE(r.read_strings("/meta/none").empty());
  EXPECT_EQ(r.attr_string("/", "units"), "SI");
  EXPECT_EQ(r.attr_string("/", "empty"), "");
  EXPECT_EQ(r.attr_double("/", "dt"), 2.5e-5);
  EXPECT_EQ(r.attr_int("/", "seed"), std::int64_t{-9'007'199'254'740'993});
  EXPECT_EQ(r.attr_double("/", "seed"), -9007199254740992.0);
  EXPECT_EQ(r.attr_string("/meta/names", "kind"), "material");
  EXPECT_TRUE(r.has("/new/group"));
  EXPECT_EQ(r.attr_double("/new/group", "rpm"), 42.0);
  EXPECT_THROW(r.attr_int("/", "dt"), std::runtime_error);
  EXPECT_THROW(r.attr_double("/", "nope"), std::runtime_error);
}

// Files from other tools (h5py, HDF5 C API) use integer datasets and
// variable-length strings, which H5Writer never produces.
TEST_F(H5File, ReaderAcceptsForeignTypes) {
  const fs::path p = file("foreign");
  {
    const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hsize_t n = 3;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const int ints[3] = {-2, 0, 7};
    const hid_t di = H5Dcreate2(f, "ints", H5T_STD_I32BE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(di, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, ints);
    const hid_t vstr = H5Tcopy(H5T_C_S1);
    H5Tset_size(vstr, H5T_VARIABLE);
    const char* words[3] = {"alpha", "", "gamma"};
    const hid_t ds = H5Dcreate2(f, "words", vstr, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, vstr, H5S_ALL, H5S_ALL, H5P_DEFAULT, words);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(f, "note", vstr, scalar, H5P_DEFAULT, H5P_DEFAULT);
    const char* note = "variable";
    H5Awrite(attr, vstr, &note);
    H5Aclose(attr);
    H5Sclose(scalar);
    H5Dclose(ds);
    H5Tclose(vstr);
    H5Dclose(di);
    H5Sclose(space);
    H5Fclose(f);
  }
  H5Reader r(p.string());
  EXPECT_EQ(r.read("/ints"), (std::vector<double>{-2.0, 0.0, 7.0}));
  EXPECT_EQ(r.read_strings("/words"), (std::vector<std::string>{"alpha", "", "gamma"}));
  EXPECT_EQ(r.attr_string("/", "note"), "variable");
  EXPECT_THROW(r.read("/words"), std::runtime_error);
}

TEST_F(H5File, HasAndDims) {
  const fs::path p = file("has");
  {
    H5Writer w(p.string());
    w.write("/g/h/d", std::vector<double>(6, 1.0), {2, 3});
  }
  H5Reader r(p.string());
  EXPECT_TRUE(r.has("/"));
  EXPECT_TRUE(r.has("/g"));
  EXPECT_TRUE(r.has("/g/h"));
  EXPECT_TRUE(r.has("/g/h/d"));
  EXPECT_FALSE(r.has("/g/x"));
  EXPECT_FALSE(r.has("/missing/deeper/still"));
  EXPECT_FALSE(r.has("/g/h/d/below_a_dataset"));
  EXPECT_EQ(r.dims("/g/h/d"), (std::vector<std::size_t>{2, 3}));
}

TEST_F(H5File, MissingDatasetThrowsWithPath) {
  const fs::path p = file("missing");
  { H5Writer w(p.string()); w.write("/present", {1.0}, {1}); }
  H5Reader r(p.string());
  try {
    r.read("/bodies/velocity");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/bodies/velocity"), std::string::npos) << msg;
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  }
  EXPECT_THROW(r.dims("/nope"), std::runtime_error);
  EXPECT_THROW(r.read_strings("/present"), std::runtime_error);
}

TEST_F(H5File, OpenFailuresNameTheFile) {
  const std::string missing = "/nonexistent_dir_millsim/none.h5";
  try {
    H5Reader r(missing);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  try {
    H5Writer w(missing);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST_F(H5File, WritingTwiceGivesIdenticalBytes) {
  const fs::path a = file("det_a");
  const fs::path b = file("det_b");
  write_sample(a);
  // HDF5 timestamps have one-second resolution, so a leak would need this gap to show.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_sample(b);
  const std::vector<char> bytes_a = bytes_of(a);
  const std::vector<char> bytes_b = bytes_of(b);
  ASSERT_GT(bytes_a.size(), 0u);
  EXPECT_EQ(bytes_a.size(), bytes_b.size());
  EXPECT_TRUE(bytes_a == bytes_b);
}

TEST_F(H5File, DatasetsListsNestedPathsSorted) {
  const fs::path p = file("list");
  {
    H5Writer w(p.string());
    w.write("/z", {1.0}, {1});
    w.write("/bodies/mass", {1.0}, {1});
    w.write_strings("/bodies/names", {"a"});
    w.write("/a/b/c/deep", {1.0}, {1});
    w.series("/frames/pos", {3});
    w.set_attr("/only/groups/here", "x", 1.0);
  }
  H5Reader r(p.string());
  EXPECT_EQ(r.datasets(), (std::vector<std::string>{"/a/b/c/deep", "/bodies/mass", "/bodies/names",
                                                    "/frames/pos", "/z"}));
}
