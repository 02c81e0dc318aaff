// The lab importer (docs/lab-data-format.md): a good folder gives the numbers in
// its files, and every bad case is refused with a message that names the file
// and the line, so a lab user can go straight to the mistake.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "lab/csv_table.hpp"
#include "lab/lab_import.hpp"

namespace fs = std::filesystem;
using millsim::InputError;
using millsim::lab::import_lab;
using millsim::lab::ImportOptions;

namespace {

// Line numbers of the good files are part of the tests below: count with care.
const char* const kMeta =
    "body = \"disk_1\"\n"                                                                    // 1
    "mass = 0.66223\n"                                                                       // 2
    "inertia = [[0.001738, -2e-6, 0.0], [-2e-6, 0.001114, 1e-6], [0.0, 1e-6, 0.001741]]\n"  // 3
    "mill_radius = 0.3\n"                                                                    // 4
    "mill_speed_percent = 75\n"                                                              // 5
    "lifters = 8\n"                                                                          // 6
    "camera_rate = 30\n";                                                                    // 7

const char* const kGyro =
    "# logger export, rad/s, body frame\n"  // 1
    "t,wx,wy,wz\n"                          // 2
    "0.000,0.1,-0.2,1.5\n"                  // 3
    "0.001,0.1,-0.2,1.6\n"                  // 4
    "\n"                                    // 5
    "0.002,0.2,-0.1,1.7\n"                  // 6
    "0.003,0.3,0.0,1.8\n";                  // 7

const char* const kTrack =
    "t,x,y\n"               // 1
    "0.0,0.10,-0.20\n"      // 2
    "0.0333,0.11,-0.19\n"   // 3
    "0.0667,0.12,-0.18\n";  // 4

class LabImport : public ::testing::Test {
 protected:
  fs::path dir;

  void SetUp() override {
    // Per-process, per-test folders so parallel ctest runs do not share files.
    dir = fs::temp_directory_path() / ("millsim_lab_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    write("meta.toml", kMeta);
    write("gyro.csv", kGyro);
    write("track.csv", kTrack);
  }
  void TearDown() override { fs::remove_all(dir); }

  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name, std::ios::binary) << text; }

  std::string error_of(const ImportOptions& opt = {}) {
    try {
      import_lab(dir.string(), opt);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the folder was accepted";
    return "";
  }

  // `where` is "FILE:LINE:" (or "FILE: KEY" where no line exists); `also` a word
  // that says what went wrong.
  void expect_error(const std::string& where, const std::string& also, const ImportOptions& opt = {}) {
    const std::string m = error_of(opt);
    RecordProperty("message", m);  // --gtest_output=xml shows every message, for review
    EXPECT_NE(m.find(where), std::string::npos) << m;
    EXPECT_NE(m.find(also), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
};

TEST_F(LabImport, GoodFolderGivesItsNumbers) {
  const auto s = import_lab(dir.string());
  EXPECT_EQ(s.source, dir.string());
  EXPECT_EQ(s.body, "disk_1");
  EXPECT_DOUBLE_EQ(s.mass, 0.66223);
  EXPECT_DOUBLE_EQ(s.inertia(0, 0), 0.001738);
  EXPECT_DOUBLE_EQ(s.inertia(0, 1), -2e-6);
  EXPECT_DOUBLE_EQ(s.inertia(1, 0), -2e-6);
  EXPECT_DOUBLE_EQ(s.inertia(1, 2), 1e-6);
  EXPECT_DOUBLE_EQ(s.inertia(2, 2), 0.001741);
  EXPECT_DOUBLE_EQ(s.mill_radius, 0.3);
  EXPECT_DOUBLE_EQ(s.mill_speed_percent, 75);
  EXPECT_EQ(s.lifters, 8);
  EXPECT_DOUBLE_EQ(s.camera_rate, 30);

  ASSERT_EQ(s.gyro.t.size(), 4u);  // the comment and the blank line are not samples
  ASSERT_EQ(s.gyro.v.size(), 4u);
  EXPECT_DOUBLE_EQ(s.gyro.t.front(), 0.0);
  EXPECT_DOUBLE_EQ(s.gyro.t.back(), 0.003);
  EXPECT_DOUBLE_EQ(s.gyro.v.front().y(), -0.2);
  EXPECT_DOUBLE_EQ(s.gyro.v.back().x(), 0.3);
  EXPECT_DOUBLE_EQ(s.gyro.v.back().z(), 1.8);

  ASSERT_EQ(s.track.t.size(), 3u);
  ASSERT_EQ(s.track.v.size(), 3u);
  EXPECT_DOUBLE_EQ(s.track.t.back(), 0.0667);
  EXPECT_DOUBLE_EQ(s.track.v.front().x(), 0.10);
  EXPECT_DOUBLE_EQ(s.track.v.back().y(), -0.18);
  EXPECT_EQ(s.track.v.back().z(), 0.0);

  EXPECT_FALSE(s.accel_1.has_value());
  EXPECT_FALSE(s.accel_2.has_value());
  EXPECT_FALSE(s.temperature_t.has_value());
  EXPECT_FALSE(s.temperature.has_value());
}

TEST_F(LabImport, OptionalFilesAreReadWhenPresent) {
  // Columns in another order, an extra text column named in the header: fine.
  write("accel.csv",
        "status,t,ax2,ay2,az2,ax1,ay1,az1\n"
        "ok,0.0,0.0,9.81,0.0,0.5,9.7,-0.1\n"
        "ok,0.001,0.1,9.80,0.0,0.6,9.6,-0.2\n"
        "clip,0.002,0.2,9.79,0.1,0.7,9.5,-0.3\n");
  write("temperature.csv",
        "t,T\n"
        "0,293.15\n"
        "1,293.40\n");
  const auto s = import_lab(dir.string());
  ASSERT_TRUE(s.accel_1 && s.accel_2);
  ASSERT_EQ(s.accel_1->t.size(), 3u);
  ASSERT_EQ(s.accel_2->t.size(), 3u);
  EXPECT_DOUBLE_EQ(s.accel_1->t.back(), 0.002);
  EXPECT_DOUBLE_EQ(s.accel_2->t.back(), 0.002);
  EXPECT_DOUBLE_EQ(s.accel_1->v.front().x(), 0.5);
  EXPECT_DOUBLE_EQ(s.accel_1->v.back().z(), -0.3);
  EXPECT_DOUBLE_EQ(s.accel_2->v.front().y(), 9.81);
  EXPECT_DOUBLE_EQ(s.accel_2->v.back().z(), 0.1);
  ASSERT_TRUE(s.temperature_t && s.temperature);
  ASSERT_EQ(s.temperature->size(), 2u);
  EXPECT_DOUBLE_EQ(s.temperature_t->back(), 1.0);
  EXPECT_DOUBLE_EQ(s.temperature->front(), 293.15);
  EXPECT_DOUBLE_EQ(s.temperature->back(), 293.40);
}

TEST_F(LabImport, SpreadsheetExportIsAccepted) {
  // UTF-8 byte-order mark, CRLF line ends, spaces around cells, a leading '+'.
  write("track.csv", "\xEF\xBB\xBFt, x, y\r\n0.0, +0.10, -0.20\r\n0.0333, 0.11 ,-0.19\r\n");
  const auto s = import_lab(dir.string());
  ASSERT_EQ(s.track.t.size(), 2u);
  EXPECT_DOUBLE_EQ(s.track.v.front().x(), 0.10);
  EXPECT_DOUBLE_EQ(s.track.v.back().x(), 0.11);
}

// ---- bad time columns --------------------------------------------------------

TEST_F(LabImport, NonMonotonicTimeNamesLineAndBothTimes) {
  write("gyro.csv", "t,wx,wy,wz\n0.000,0,0,1\n0.002,0,0,1\n0.001,0,0,1\n");
  expect_error("gyro.csv:4:", "t = 0.001 s after t = 0.002 s on line 3");
}

TEST_F(LabImport, RepeatedTimeIsRefused) {
  write("gyro.csv", "t,wx,wy,wz\n0.000,0,0,1\n0.001,0,0,1\n0.001,0,0,1\n");
  expect_error("gyro.csv:4:", "does not increase");
}

TEST_F(LabImport, GapNamesLineAndLength) {
  write("track.csv", "t,x,y\n0.0,0.1,-0.2\n0.0333,0.1,-0.2\n0.0667,0.1,-0.2\n0.9,0.1,-0.2\n");
  expect_error("track.csv:5:", "gap of 0.8333 s");
}

TEST_F(LabImport, GapLimitIsAnOption) {
  write("track.csv", "t,x,y\n0.0,0.1,-0.2\n0.8,0.1,-0.2\n");
  ImportOptions opt;
  opt.max_gap_s = 1.0;
  EXPECT_NO_THROW(import_lab(dir.string(), opt));
  EXPECT_THROW(import_lab(dir.string()), InputError);
}

TEST_F(LabImport, MillisecondsForSecondsGetAHint) {
  write("gyro.csv", "t,wx,wy,wz\n0,0,0,1\n1,0,0,1\n2,0,0,1\n");
  expect_error("gyro.csv:3:", "milliseconds");
}

TEST_F(LabImport, FewerThanTwoRowsIsRefused) {
  write("track.csv", "t,x,y\n0.0,0.1,-0.2\n");
  expect_error("track.csv:", "at least 2");
}

// ---- bad cells -----------------------------------------------------------------

TEST_F(LabImport, NaNIsRefusedNotSkipped) {
  write("gyro.csv", "t,wx,wy,wz\n0.000,0.1,0.2,1.5\n0.001,NaN,0.2,1.5\n0.002,0.1,0.2,1.5\n");
  expect_error("gyro.csv:3:", "'NaN'");
}

TEST_F(LabImport, InfinityIsRefused) {
  write("gyro.csv", "t,wx,wy,wz\n0.000,0.1,0.2,1.5\n0.001,0.1,-inf,1.5\n");
  expect_error("gyro.csv:3:", "'-inf' is not a finite number");
}

TEST_F(LabImport, NonNumberCellIsQuoted) {
  write("gyro.csv", "t,wx,wy,wz\n0.000,0.1,0.2,1.5\n# a comment moves nothing\n0.001,0.1x,0.2,1.5\n");
  expect_error("gyro.csv:4:", "column 'wx': '0.1x' is not a number");
}

TEST_F(LabImport, EmptyCellIsRefused) {
  write("track.csv", "t,x,y\n0.0,0.1,-0.2\n0.0333,,-0.2\n");
  expect_error("track.csv:3:", "empty cell");
}

TEST_F(LabImport, WrongColumnCountIsRefused) {
  write("track.csv", "t,x,y\n0.0,0.10,-0.20\n0.0333,0.11,-0.19\n0.0667,0.12\n");
  expect_error("track.csv:4:", "2 fields, but the header (line 1) has 3");
}

TEST_F(LabImport, DecimalCommaGetsAHint) {
  write("track.csv", "t,x,y\n0,0,10,-0,20\n");
  expect_error("track.csv:2:", "decimal commas");
}

TEST_F(LabImport, MissingColumnIsNamed) {
  write("gyro.csv", "# no wz\nt,wx,wy\n0.000,0.1,0.2\n0.001,0.1,0.2\n");
  expect_error("gyro.csv:2:", "missing column 'wz'");
}

TEST_F(LabImport, DuplicateColumnIsRefused) {
  write("track.csv", "t,x,y,x\n0.0,0.1,-0.2,0.1\n0.0333,0.1,-0.2,0.1\n");
  expect_error("track.csv:1:", "'x' appears twice");
}

TEST_F(LabImport, EmptyFileIsRefused) {
  write("gyro.csv", "# nothing but a comment\n\n");
  expect_error("gyro.csv: ", "empty file");
}

TEST_F(LabImport, MissingFileIsNamed) {
  fs::remove(dir / "track.csv");
  expect_error("track.csv: ", "no such file");
}

TEST_F(LabImport, LookAlikeFileIsNotSkippedSilently) {
  write("Accel.csv", "t,ax1,ay1,az1,ax2,ay2,az2\n0,0,9.8,0,0,9.8,0\n0.001,0,9.8,0,0,9.8,0\n");
  expect_error("Accel.csv: ", "'accel.csv'");
}

// ---- units that cannot be right ----------------------------------------------

TEST_F(LabImport, PixelsInTrackAreCalledOut) {
  write("track.csv", "t,x,y\n0.0,0.10,-0.20\n0.0333,412,318\n");
  expect_error("track.csv:3:", "pixels");
}

TEST_F(LabImport, MillimetresInTrackAreCalledOut) {
  write("track.csv", "t,x,y\n0.0,100,-200\n0.0333,110,-190\n");
  expect_error("track.csv:2:", "millimetres");
}

TEST_F(LabImport, CelsiusIsCalledOut) {
  write("temperature.csv", "t,T\n0,293.15\n1,20.5\n");
  expect_error("temperature.csv:3:", "Celsius");
}

TEST_F(LabImport, DegreesPerSecondInGyroAreCalledOut) {
  write("gyro.csv", "t,wx,wy,wz\n0.000,0,0,1.5\n0.001,0,0,171.9\n");
  expect_error("gyro.csv:3:", "rad/s");
}

TEST_F(LabImport, MillimetresPerSecondSquaredInAccelAreCalledOut) {
  write("accel.csv", "t,ax1,ay1,az1,ax2,ay2,az2\n0,0,9.8,0,0,9.8,0\n0.001,0,9.8,0,0,9810,0\n");
  expect_error("accel.csv:3:", "accelerometer 2");
}

TEST_F(LabImport, TimeInAccelIsCheckedToo) {
  write("accel.csv", "t,ax1,ay1,az1,ax2,ay2,az2\n0.001,0,9.8,0,0,9.8,0\n0.0,0,9.8,0,0,9.8,0\n");
  expect_error("accel.csv:3:", "does not increase");
}

// ---- meta.toml ---------------------------------------------------------------

TEST_F(LabImport, MissingMetaKeyIsNamed) {
  // A missing key has no line of its own: the message names the file and the key.
  std::string meta = kMeta;
  meta.erase(meta.find("mass = "), std::string("mass = 0.66223\n").size());
  write("meta.toml", meta);
  expect_error("meta.toml: mass: missing", "kg");
}

TEST_F(LabImport, UnknownMetaKeyIsNamedWithItsLine) {
  write("meta.toml", std::string(kMeta) + "colour = \"blue\"\n");
  expect_error("meta.toml:8: colour", "unknown key");
}

TEST_F(LabImport, MisspeltMetaKeyIsReportedAsItself) {
  std::string meta = kMeta;
  meta.replace(meta.find("mass = "), 4, "mas ");
  write("meta.toml", meta);
  expect_error("meta.toml:2: mas:", "unknown key");
}

TEST_F(LabImport, AsymmetricInertiaIsRefused) {
  std::string meta = kMeta;
  meta.replace(meta.find("[-2e-6, 0.001114"), 6, "[-3e-6");
  write("meta.toml", meta);
  expect_error("meta.toml:3: inertia", "not symmetric");
}

TEST_F(LabImport, IndefiniteInertiaIsRefused) {
  std::string meta = kMeta;
  meta.replace(meta.find("0.001114"), 8, "-0.00111");
  write("meta.toml", meta);
  expect_error("meta.toml:3: inertia", "not positive definite");
}

TEST_F(LabImport, MisshapenInertiaIsRefused) {
  std::string meta = kMeta;
  meta.replace(meta.find(", 0.001741]"), 11, "]");
  write("meta.toml", meta);
  expect_error("meta.toml:3: inertia", "3x3");
}

TEST_F(LabImport, MetaRangesAreChecked) {
  std::string meta = kMeta;
  meta.replace(meta.find("= 75"), 4, "= 300");
  write("meta.toml", meta);
  expect_error("meta.toml:5: mill_speed_percent", "got 300");

  meta = kMeta;
  meta.replace(meta.find("= 8"), 3, "= -1");
  write("meta.toml", meta);
  expect_error("meta.toml:6: lifters", ">= 0");

  meta = kMeta;
  meta.replace(meta.find("= 0.3"), 5, "= \"0.3\"");
  write("meta.toml", meta);
  expect_error("meta.toml:4: mill_radius", "number");
}

TEST_F(LabImport, MetaSyntaxErrorHasItsLine) {
  write("meta.toml", std::string(kMeta) + "camera = \n");
  expect_error("meta.toml:8:", "");
}

TEST_F(LabImport, MissingFolderIsNamed) {
  try {
    import_lab((dir / "nope").string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope: no such folder"), std::string::npos) << e.what();
  }
}

// ---- torque.csv and gyro_range (optional) ------------------------------------

TEST_F(LabImport, TorqueCsvIsReadWithItsParts) {
  // Per-part columns in any order, an extra text column, a comment line.
  write("torque.csv",
        "# shaft torque logger, N m\n"
        "t,torque_back,torque,status,torque_shell\n"
        "0.00,0.5,10,ok,9.5\n"
        "0.01,0.25,11,ok,10.75\n"
        "0.02,1,12,ok,11\n");
  const auto s = import_lab(dir.string());
  ASSERT_TRUE(s.drive_torque);
  const auto& d = *s.drive_torque;
  EXPECT_EQ(d.source, "torque.csv");
  EXPECT_EQ(d.t, (std::vector<double>{0.00, 0.01, 0.02}));
  EXPECT_EQ(d.torque, (std::vector<double>{10, 11, 12}));
  ASSERT_EQ(d.part_names, (std::vector<std::string>{"back", "shell"}));  // header order
  EXPECT_EQ(d.part_torque[0], (std::vector<double>{0.5, 0.25, 1}));
  EXPECT_EQ(d.part_torque[1], (std::vector<double>{9.5, 10.75, 11}));
}

TEST_F(LabImport, TorqueCsvIsOptionalAndMayHaveNoParts) {
  EXPECT_FALSE(import_lab(dir.string()).drive_torque);
  write("torque.csv", "t,torque\n0,10\n0.01,11\n");
  const auto s = import_lab(dir.string());
  ASSERT_TRUE(s.drive_torque);
  EXPECT_TRUE(s.drive_torque->part_names.empty());
  EXPECT_EQ(s.drive_torque->torque, (std::vector<double>{10, 11}));
}

TEST_F(LabImport, BadTorqueRowIsRefusedWithFileAndLine) {
  write("torque.csv", "t,torque,torque_shell\n0,10,9\n# a comment moves nothing\n0.01,10.5,9x\n");
  expect_error("torque.csv:4:", "column 'torque_shell': '9x' is not a number");
  write("torque.csv", "t,torque\n0,10\n0.02,10\n0.01,10\n");
  expect_error("torque.csv:4:", "time does not increase");
  write("torque.csv", "t,torque\n0,10\n0.01,10\n0.9,10\n");
  expect_error("torque.csv:4:", "gap of 0.89 s");
  write("torque.csv", "t,torque_shell\n0,10\n0.01,10\n");
  expect_error("torque.csv:1:", "missing column 'torque'");
  write("torque.csv", "t,torque,torque_\n0,10,1\n0.01,10,1\n");
  expect_error("torque.csv: ", "column 'torque_' names no part");
  write("torque.csv", "t,torque\n0,10\n");
  expect_error("torque.csv: ", "at least 2");
}

TEST_F(LabImport, TorqueLookAlikeIsNotSkippedSilently) {
  write("Torque.csv", "t,torque\n0,10\n0.01,11\n");
  expect_error("Torque.csv: ", "'torque.csv'");
}

TEST_F(LabImport, GyroRangeIsOptionalAndChecked) {
  EXPECT_FALSE(import_lab(dir.string()).gyro_range);
  write("meta.toml", std::string(kMeta) + "gyro_range = 5.23\n");
  const auto s = import_lab(dir.string());
  ASSERT_TRUE(s.gyro_range);
  EXPECT_DOUBLE_EQ(*s.gyro_range, 5.23);
  EXPECT_EQ(s.gyro_range_source, "meta");
  write("meta.toml", std::string(kMeta) + "gyro_range = 0\n");
  expect_error("meta.toml:8: gyro_range", "> 0");
  write("meta.toml", std::string(kMeta) + "gyro_range = \"5.23\"\n");
  expect_error("meta.toml:8: gyro_range", "number");
  // The others stay required.
  std::string meta = kMeta;
  meta.erase(meta.find("camera_rate"));
  write("meta.toml", meta + "gyro_range = 5.23\n");
  expect_error("meta.toml: camera_rate: missing", "Hz");
}

TEST_F(LabImport, AccelOffsetsAreOptionalAndChecked) {
  EXPECT_FALSE(import_lab(dir.string()).accel_offsets);
  write("meta.toml", std::string(kMeta) + "accel_offsets = [[0.03, 0, 0], [-0.03, 0.0, 0.001]]\n");
  const auto s = import_lab(dir.string());
  ASSERT_TRUE(s.accel_offsets);
  EXPECT_DOUBLE_EQ((*s.accel_offsets)[0].x(), 0.03);
  EXPECT_DOUBLE_EQ((*s.accel_offsets)[1].x(), -0.03);
  EXPECT_DOUBLE_EQ((*s.accel_offsets)[1].z(), 0.001);
  write("meta.toml", std::string(kMeta) + "accel_offsets = [0.03, 0, 0]\n");
  expect_error("meta.toml:8: accel_offsets", "2x3 array");
  write("meta.toml", std::string(kMeta) + "accel_offsets = [[0.03, 0, 0], [-0.03, 0]]\n");
  expect_error("meta.toml:8: accel_offsets", "2x3 array");
  write("meta.toml", std::string(kMeta) + "accel_offsets = [[0.03, 0, 0], [-0.03, \"0\", 0]]\n");
  expect_error("meta.toml:8: accel_offsets", "row 2 must hold 3 finite numbers");
  write("meta.toml", std::string(kMeta) + "accel_offsets = [[0.03, 0, 0], [0.03, 0, 0]]\n");
  expect_error("meta.toml:8: accel_offsets", "same point");
}

// ---- the CSV reader on its own -------------------------------------------------

TEST_F(LabImport, CsvReaderKeepsAskedColumnsInAskedOrder) {
  write("t.csv", "# c\nb,a,note\n1,2,x\n\n3,4,y\n");
  const auto t = millsim::lab::read_csv((dir / "t.csv").string(), {"a", "b"});
  ASSERT_EQ(t.columns, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(std::vector<double>(t.rows[0].begin(), t.rows[0].end()), (std::vector<double>{2, 1}));
  EXPECT_EQ(std::vector<double>(t.rows[1].begin(), t.rows[1].end()), (std::vector<double>{4, 3}));
  EXPECT_EQ(t.line, (std::vector<int>{3, 5}));

  // Asking for no columns asks for all of them, so the text column must now be numbers.
  try {
    millsim::lab::read_csv((dir / "t.csv").string(), {});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:3: column 'note': 'x' is not a number"), std::string::npos) << e.what();
  }
}

}  // namespace
