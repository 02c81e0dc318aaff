#define GL_GLEXT_PROTOTYPES 1
#include "gl_shaders.hpp"

#include <GL/glext.h>

#include <stdexcept>
#include <string>

namespace millsim::render {
namespace {

// Fixed-function lighting of one white directional light, an infinite viewer
// and a global ambient term, written out per fragment so the shadow test can
// scale the direct part. The camera's eye frame is the world translated by the
// camera position (no rotation), so directions are the same in both.
const char* kShade = R"(
uniform vec3 u_light;       // unit, towards the light
uniform vec3 u_color;
uniform float u_spec, u_shin;
uniform bool u_shadows, u_depth_only;
uniform sampler2DShadow u_shadow_map;
uniform mat4 u_light_tex;   // world -> shadow-map texture coordinates
uniform vec3 u_cam;         // camera position, world
const float kAmbient = 0.35, kDiffuse = 0.72, kSpecular = 0.5;
// The light's part: diffuse and specular, before the shadow test.
vec3 direct(vec3 n) {
  float nl = max(dot(n, u_light), 0.0);
  vec3 c = u_color * (kDiffuse * nl);
  if (nl > 0.0) c += vec3(kSpecular * u_spec * pow(max(dot(n, normalize(u_light + vec3(0.0, 0.0, 1.0))), 0.0), u_shin));
  return c;
}
float lit(vec3 eye_pos) {
  return u_shadows ? textureProj(u_shadow_map, u_light_tex * vec4(eye_pos + u_cam, 1.0)) : 1.0;
}
)";

// Meshes are lit per vertex, as fixed-function GL does (their normals are flat
// or finely tessellated); only the shadow test runs per fragment.
const char* kMeshVertexMain = R"(
out vec3 v_p;
out vec3 v_direct;
void main() {
  vec4 e = gl_ModelViewMatrix * gl_Vertex;
  v_p = e.xyz;
  v_direct = u_depth_only ? vec3(0.0) : direct(normalize(gl_NormalMatrix * gl_Normal));
  gl_Position = gl_ProjectionMatrix * e;
}
)";

const char* kMeshFragmentMain = R"(
in vec3 v_p;
in vec3 v_direct;
void main() {
  if (u_depth_only) { gl_FragColor = vec4(0.0); return; }
  gl_FragColor = vec4(min(u_color * kAmbient + lit(v_p) * v_direct, vec3(1.0)), 1.0);
}
)";

// One quad a sphere, in the plane that touches the sphere's front pole, sized
// to the sphere's projection onto that plane: every point q of the sphere lies
// behind the plane, so its image is q scaled by z_f / q.z in [s_min, 1]. The
// quad is in front of the surface everywhere, hence "depth_greater" below
// (conservative depth) keeps the early depth test valid.
const char* kSphereVertex = R"(#version 130
in vec4 a_sphere;   // centre (world), radius
in vec2 a_corner;   // -1 or +1 in x and y
uniform bool u_ortho;
out vec3 v_p;
flat out vec3 v_c;
flat out float v_r;
void main() {
  vec3 c = (gl_ModelViewMatrix * vec4(a_sphere.xyz, 1.0)).xyz;
  float r = a_sphere.w;
  float zf = c.z + r;
  vec2 lo = c.xy - vec2(r), hi = c.xy + vec2(r);
  if (!u_ortho) {
    float s = zf / (c.z - r);
    lo = min(lo, lo * s);
    hi = max(hi, hi * s);
  }
  vec2 m = 0.5 * (hi - lo) * 1.01;
  vec2 mid = 0.5 * (hi + lo);
  v_p = vec3(mid + a_corner * m, zf);
  v_c = c;
  v_r = r;
  gl_Position = gl_ProjectionMatrix * vec4(v_p, 1.0);
}
)";

const char* kSphereFragmentMain = R"(
#ifdef GL_ARB_conservative_depth
layout(depth_greater) out float gl_FragDepth;
#endif
uniform bool u_ortho;
in vec3 v_p;
flat in vec3 v_c;
flat in float v_r;
void main() {
  vec3 d = u_ortho ? vec3(0.0, 0.0, -1.0) : normalize(v_p);
  vec3 oc = v_p - v_c;
  float b = dot(oc, d);
  float disc = b * b - (dot(oc, oc) - v_r * v_r);
  if (disc < 0.0) discard;
  vec3 hit = v_p + (-b - sqrt(disc)) * d;
  vec4 clip = gl_ProjectionMatrix * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
  if (u_depth_only) { gl_FragColor = vec4(0.0); return; }
  gl_FragColor = vec4(min(u_color * kAmbient + lit(hit) * direct((hit - v_c) / v_r), vec3(1.0)), 1.0);
}
)";

GLuint compile(GLenum type, const std::string& src, const char* what) {
  const GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("renderer: ") + what + " shader: " + log);
  }
  return s;
}

GlProgram link(const std::string& vs, const std::string& fs, const char* what) {
  GlProgram p;
  p.id = glCreateProgram();
  glAttachShader(p.id, compile(GL_VERTEX_SHADER, vs, what));
  glAttachShader(p.id, compile(GL_FRAGMENT_SHADER, fs, what));
  glLinkProgram(p.id);
  GLint ok = 0;
  glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(p.id, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("renderer: ") + what + " program: " + log);
  }
  auto u = [&](const char* n) { return glGetUniformLocation(p.id, n); };
  p.light = u("u_light");
  p.color = u("u_color");
  p.spec = u("u_spec");
  p.shin = u("u_shin");
  p.shadows = u("u_shadows");
  p.shadow_map = u("u_shadow_map");
  p.light_tex = u("u_light_tex");
  p.cam = u("u_cam");
  p.depth_only = u("u_depth_only");
  p.ortho = u("u_ortho");
  p.a_sphere = glGetAttribLocation(p.id, "a_sphere");
  p.a_corner = glGetAttribLocation(p.id, "a_corner");
  return p;
}

// The extension line must come right after #version.
std::string source(const char* main_part, bool conservative = false) {
  std::string s = "#version 130\n";
  if (conservative) s += "#extension GL_ARB_conservative_depth : enable\n";
  return s + kShade + main_part;
}

}  // namespace

GlProgram make_mesh_program() { return link(source(kMeshVertexMain), source(kMeshFragmentMain), "mesh"); }

GlProgram make_sphere_program() {
  return link(kSphereVertex, source(kSphereFragmentMain, true), "sphere impostor");
}

}  // namespace millsim::render
