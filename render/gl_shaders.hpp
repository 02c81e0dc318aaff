#pragma once
// The renderer's two GLSL programs (compatibility profile, GLSL 1.30), built on
// llvmpipe through OSMesa: one lights triangle meshes per fragment, one draws
// the charge's spheres as ray-traced impostors (one quad each, exact silhouette
// and depth). Both take the shadow test in the same pass, so a frame costs one
// depth pass from the light and one pass from the camera. docs/rendering.md.
#include <GL/gl.h>

namespace millsim::render {

struct GlProgram {
  GLuint id = 0;
  // Uniform locations shared by both programs.
  GLint light = -1, color = -1, spec = -1, shin = -1, shadows = -1, shadow_map = -1, light_tex = -1, cam = -1,
        depth_only = -1, ortho = -1;
  GLint a_sphere = -1, a_corner = -1;  // impostor attributes; -1 in the mesh program
};

// Compiles and links; throws std::runtime_error with the driver's log on failure.
GlProgram make_mesh_program();
GlProgram make_sphere_program();

}  // namespace millsim::render
