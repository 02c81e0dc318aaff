// The bad-input table of issue 14: each row is a command line a careless user
// or script could type, the exit code and the exact first line of stderr it
// must give, and a path that must not exist afterwards. Inputs the rows try to
// overwrite are compared byte for byte at the end. New refusals add a row.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "media/image.hpp"
#include "media/png_io.hpp"
#include "test_io.hpp"

namespace fs = std::filesystem;

namespace millsim::test {
namespace {

struct Row {
  std::string what;
  std::string args;      // after `millsim`; {D} is the test folder, {S} the scene, {M} its shell mesh
  int rc;
  std::string err;       // the first line of stderr, exact unless `prefix`
  std::string absent;    // must not exist afterwards ("" = nothing to check)
  bool prefix = false;
  int signal = 0;        // sent once the run's temporary output exists, for the exit-path rows
};

std::string fill(std::string s, const TempDir& d, const std::string& mesh) {
  for (const auto& [k, v] : {std::pair<std::string, std::string>{"{D}", d.path.string()}, {"{S}", d / "s.toml"},
                             {"{M}", mesh}})
    for (std::size_t p; (p = s.find(k)) != std::string::npos;) s.replace(p, k.size(), v);
  return s;
}

int sh(const std::string& cmd) { return WEXITSTATUS(std::system(("sh -c '" + cmd + "'").c_str())); }

TEST(BadInput, TableOfRefusals) {
  TempDir d;
  std::string scene = read_text(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml");
  const std::string from = "../assets/", to = std::string(MILLSIM_SOURCE_DIR) + "/assets/";
  for (std::size_t p; (p = scene.find(from)) != std::string::npos;) scene.replace(p, from.size(), to);
  // The meshes are copied so that a failure here could not damage the shipped ones.
  fs::copy_file(to + "lab-mill-2d/shell.stl", d / "shell.stl");
  const std::string shell_ref = to + "lab-mill-2d/shell.stl";
  scene.replace(scene.find(shell_ref), shell_ref.size(), d / "shell.stl");
  std::ofstream(d / "s.toml") << scene;
  const std::string mesh = d / "shell.stl", bin = MILLSIM_BINARY;
  const std::string quick = " --duration 0.05 --set simulation.settle_time=0.05 -q";

  // A complete run to read, and a copy marked incomplete as a killed writer's file would be.
  ASSERT_EQ(sh(fill(bin + " run {S} -o {D}/run.h5" + quick + " > /dev/null", d, mesh)), 0);
  fs::copy_file(d / "run.h5", d / "inc.h5");
  {
    const hid_t f = H5Fopen((d / "inc.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t a = H5Aopen(f, "complete", H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const std::int64_t zero = 0;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT64, &zero), 0);
    H5Aclose(a);
    H5Fclose(f);
  }
  std::ofstream(d / "corr.csv") << "frame,x_px,y_px\n";
  fs::create_directories(d / "folder");
  // A temporary of the same OUT whose writer was killed (no such pid).
  std::ofstream(d / "fresh.h5.tmp-4194303") << "stale";
  std::string dup = scene;
  dup.replace(dup.find("name = \"disk_2\""), 15, "name = \"disk_1\"");
  std::ofstream(d / "dup.toml") << dup;
  // 7. A shell mesh with a NaN vertex (ASCII STL), in a copy of the scene.
  std::ofstream(d / "nan.stl") << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                  "vertex 0 nan 0\nendloop\nendfacet\nendsolid t\n";
  std::string nan_scene = scene;
  nan_scene.replace(nan_scene.find(d / "shell.stl"), (d / "shell.stl").size(), d / "nan.stl");
  std::ofstream(d / "nan.toml") << nan_scene;
  // 8. Two 320 x 240 frames and a correction far outside them.
  fs::create_directories(d / "frames");
  for (const char* name : {"f0.png", "f1.png"}) tracker::write_png(tracker::Image(320, 240), d / ("frames/" + std::string(name)));
  std::ofstream(d / "outcorr.csv") << "frame,x_px,y_px\n0,-5000,99999\n";
  const std::string before_scene = read_text(d / "s.toml"), before_mesh = read_text(mesh),
                    before_run = read_text(d / "run.h5"), before_corr = read_text(d / "corr.csv");

  const std::string E = "millsim: error: ";
  const std::string inc = ": not a complete run (attribute complete is missing or 0)";
  const std::vector<Row> table = {
      // 1. Output paths, refused before any work.
      {"-o is the scene", "run {S} -o {S}" + quick, 2, E + "--out {S}: is the input {S}; not overwriting it", ""},
      {"-o is a mesh", "run {S} -o {M}" + quick, 2, E + "--out {M}: is the input {M}; not overwriting it", ""},
      {"-o is empty", "run {S} -o \"\"" + quick, 2, E + "--out '': empty path", ""},
      {"-o is a folder", "run {S} -o {D}/folder" + quick, 2,
       E + "--out {D}/folder: exists and is not a regular file (a folder)", ""},
      {"-o is /dev/null", "run {S} -o /dev/null" + quick, 2, E + "--out /dev/null: exists and is not a regular file", ""},
      {"-o in a missing folder", "run {S} -o {D}/none/out.h5" + quick, 2,
       E + "--out {D}/none/out.h5: folder {D}/none does not exist", "{D}/none"},
      {"track --out is its corrections file", "track {D}/frames --corrections {D}/corr.csv --out {D}/corr.csv", 2,
       E + "--out {D}/corr.csv: is the input {D}/corr.csv; not overwriting it", ""},
      {"render --out is the run", "render {D}/run.h5 --out {D}/run.h5", 2,
       E + "--out {D}/run.h5: is the input {D}/run.h5; not overwriting it", ""},
      {"export-xdmf --out is the run", "export-xdmf {D}/run.h5 --out {D}/run.h5", 2,
       E + "--out {D}/run.h5: is the input {D}/run.h5; not overwriting it", ""},
      {"export-lab --out holds the run", "export-lab {D}/run.h5 --out {D}", 2,
       E + "--out {D}: holds the input {D}/run.h5; not replacing it", ""},
      {"measure --json is the run", "measure {D}/run.h5 --json {D}/run.h5", 2,
       E + "--json {D}/run.h5: is the input {D}/run.h5; not overwriting it", ""},
      {"compare --json is an input", "compare {D}/run.h5 {D}/run.h5 --json {D}/run.h5", 2,
       E + "--json {D}/run.h5: is the input {D}/run.h5; not overwriting it", ""},
      // 4. Every exit path removes the temporary; a killed run's stale one is removed by the next.
      // (A duplicate [[instrumented]] name once failed only after the writer had
      // opened; since item 3 the scene reader refuses it first. No temporary either way.)
      {"duplicate instrumented name", "run {D}/dup.toml -o {D}/dup.h5" + quick, 2,
       E + "{D}/dup.toml: instrumented.1.name: \"disk_1\" names another [[instrumented]] body already", "{D}/dup.h5.tmp-",
       true},
      {"SIGHUP during run", "run {S} -o {D}/hup.h5 --duration 100 -q", 130, "millsim run: interrupted at t = ",
       "{D}/hup.h5.tmp-", true, SIGHUP},
      {"SIGQUIT during run", "run {S} -o {D}/quit.h5 --duration 100 -q", 130, "millsim run: interrupted at t = ",
       "{D}/quit.h5.tmp-", true, SIGQUIT},
      {"stale temporary of a dead pid", "run {S} -o {D}/fresh.h5" + quick, 0, "", "{D}/fresh.h5.tmp-4194303"},
      // 5. Command-line values, refused as --set refuses them.
      {"--duration -1", "run {S} -o {D}/x.h5 --duration -1 -q", 2, E + "--duration -1: must be >= 0", "{D}/x.h5"},
      {"--duration nan", "run {S} -o {D}/x.h5 --duration nan -q", 2, E + "--duration nan: must be finite", "{D}/x.h5"},
      {"--seed -5", "run {S} -o {D}/x.h5 --seed -5" + quick, 2, E + "--seed -5: must be >= 0", "{D}/x.h5"},
      {"measure --from nan", "measure {D}/run.h5 --from nan", 2, E + "--from nan: must be a number", ""},
      {"measure --y0 floor", "measure {D}/run.h5 --y0 floor", 2, E + "--y0 floor: must be 'shell' or 'axis'", ""},
      {"hull with a diameter", "run {S} -o {D}/x.h5 --set charge.shape='\"hull\"'" + quick, 2,
       E + "{D}/s.toml: charge.diameter: a hull's size is its mesh's (scale it with scale)", "{D}/x.h5"},
      {"gyroscopic step misspelt", "run {S} -o {D}/x.h5 --set simulation.gyroscopic='\"implicit\"'" + quick, 2,
       E + "--set simulation.gyroscopic: must be \"splitting\" or \"bullet\"", "{D}/x.h5"},
      // 2. The meshes must be the mill the scene describes.
      {"mill.radius against the mesh", "run {S} -o {D}/x.h5 --set mill.radius=0.5" + quick, 2,
       E + "--set mill.radius: 0.5 m, but the mill's shell (its part of least reach) reaches r = 0.762 m from the "
           "axis (check mill.scale, mill.axis and mill.offset)", "{D}/x.h5"},
      {"mill.length against the mesh", "run {S} -o {D}/x.h5 --set mill.length=0.05" + quick, 2,
       E + "--set mill.length: 0.05 m, but the mill's meshes span z = 0..0.1016 m along the axis (check mill.scale, "
           "mill.axis and mill.offset)", "{D}/x.h5"},
      // 6. Readers refuse a run file that was never completed.
      {"measure incomplete", "measure {D}/inc.h5", 2, E + "{D}/inc.h5" + inc, ""},
      {"compare incomplete", "compare {D}/inc.h5 {D}/run.h5", 2, E + "{D}/inc.h5" + inc, ""},
      {"export-lab incomplete", "export-lab {D}/inc.h5 --out {D}/lab", 2, E + "{D}/inc.h5" + inc, "{D}/lab"},
      {"export-xdmf incomplete", "export-xdmf {D}/inc.h5", 2, E + "{D}/inc.h5" + inc, "{D}/inc.xmf"},
      {"render incomplete", "render {D}/inc.h5 --out {D}/inc.mp4", 2, E + "{D}/inc.h5" + inc, "{D}/inc.mp4"},
      {"track-validate incomplete", "track-validate {D}/inc.h5", 2, E + "{D}/inc.h5" + inc, ""},
      {"run --restart incomplete", "run {S} -o {D}/re.h5 --restart {D}/inc.h5" + quick, 2, E + "{D}/inc.h5" + inc, "{D}/re.h5"},
      {"measure --plots into a file", "measure {D}/run.h5 --plots {D}/run.h5", 2,
       E + "--plots {D}/run.h5: is the input {D}/run.h5; not overwriting it", ""},
      // 7. A non-finite mesh vertex is refused, naming the file and the vertex.
      {"NaN mesh vertex", "run {D}/nan.toml -o {D}/nan.h5" + quick, 2,
       E + "{D}/nan.toml: mill.parts.0.mesh: {D}/nan.stl: vertex 2 (0, nan, 0) of face 0 is not finite", "{D}/nan.h5"},
      // 8. A tracker correction outside the frame, refused once the frame size is known.
      {"correction outside the frame", "track {D}/frames --corrections {D}/outcorr.csv --out {D}/t.csv", 2,
       E + "{D}/outcorr.csv:2: correction (-5000, 99999) px of frame 0 is outside the 320 x 240 px frame "
           "(x in [0, 320), y in [0, 240))",
       "{D}/t"},
      // 3 (fuzzing, docs/fuzzing.md): sizes derived or read as int are bounded before the cast.
      {"lifters past int", "run {S} -o {D}/x.h5 --set mill.lifters=4294967308" + quick, 2,
       E + "--set mill.lifters: must be at most 100000 (got 4294967308)", "{D}/x.h5"},
      {"threads past int", "run {S} -o {D}/x.h5 --set simulation.threads=4294967297" + quick, 2,
       E + "--set simulation.threads: is out of range (got 4294967297)", "{D}/x.h5"},
  };
  for (const Row& r : table) {
    const std::string err = d / "err.txt";
    std::string cmd = bin + " " + fill(r.args, d, mesh) + " > /dev/null 2> " + err;
    if (r.signal) {
      // Sent once the run's temporary output exists (its handlers are installed before
      // any file is opened), not after a fixed second: on a loaded machine the process
      // may not have got that far, and the default action would end it.
      const std::string a = fill(r.args, d, mesh);
      const auto o = a.find("-o ");
      std::string ready = "sleep 1";
      if (o != std::string::npos) {
        const std::string out = a.substr(o + 3, a.find(' ', o + 3) - (o + 3));
        ready = "for i in $(seq 1200); do ls " + out + ".tmp-* > /dev/null 2>&1 && break; sleep 0.05; done";
      }
      cmd = "(" + cmd + ") & p=$!; " + ready + "; kill -" + std::to_string(r.signal) + " $p; wait $p";
    }
    // Under sh -c '...', so the rows' own quotes must be double quotes.
    const int rc = sh(cmd);
    const std::string text = read_text(err), first = text.substr(0, text.find('\n'));
    const std::string want = fill(r.err, d, mesh);
    EXPECT_EQ(rc, r.rc) << r.what << ": " << text;
    if (r.prefix)
      EXPECT_EQ(first.substr(0, want.size()), want) << r.what;
    else
      EXPECT_EQ(first, want) << r.what;
    if (r.rc != 0 && !r.signal) {
      EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << r.what << ": one line: " << text;
    }
    if (!r.absent.empty()) {
      const std::string gone = fill(r.absent, d, mesh);
      for (const auto& e : fs::directory_iterator(fs::path(gone).parent_path()))
        EXPECT_NE(e.path().string().rfind(gone, 0), 0u) << r.what << ": left " << e.path();
    }
  }
  EXPECT_EQ(read_text(d / "s.toml"), before_scene);
  EXPECT_EQ(read_text(mesh), before_mesh);
  EXPECT_EQ(read_text(d / "run.h5"), before_run);
  EXPECT_EQ(read_text(d / "corr.csv"), before_corr);
}

}  // namespace
}  // namespace millsim::test
