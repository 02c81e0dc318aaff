// Fuzz target: the mesh loader (assimp underneath), as a scene's [[mill.parts]] mesh
// reaches it (docs/fuzzing.md).
//
// Input: the bytes of a mesh file, written to FOLDER/part.stl (ASCII or binary STL;
// assimp picks another reader when the bytes say another format). A mesh that loads
// is then checked for winding about the origin, as read_mill_parts does.
//
// The only accepted failure is millsim::InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "geometry/mesh_loader.hpp"

// LeakSanitizer reads this in any ASan build (libFuzzer's, scripts/sanitize.sh's), whatever
// LSAN_OPTIONS says. assimp's ASCII STL loader leaks the meshes it built when it refuses
// a facet of fewer than 3 vertices ("STL: Invalid number of vertices"): upstream
// assimp/assimp#5946, found there by fuzzing too; Debian 12 ships assimp 5.2.5. Not
// millsim's memory (load_mesh refuses the file with that message); the input is
// corpus/mesh/assimp-stl-leak.stl. Only stacks in libassimp are suppressed.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = millsim::fuzz::scratch_dir("mesh") / "part.stl";
  millsim::fuzz::write_bytes(path, reinterpret_cast<const char*>(data), size);
  try {
    const millsim::TriangleMesh m = millsim::load_mesh(path.string(), 1.0, "fuzz.toml: mill.parts.0.mesh");
    millsim::validate_inward(m, millsim::Vec3(0, 0, 0), "fuzz.toml: mill.parts.0.mesh");
  } catch (const millsim::InputError& e) {
    millsim::fuzz::note(e.what());
  }
  return 0;
}
