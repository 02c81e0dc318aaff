#pragma once
// The abstract scene of one output sample of a run, with no GL in it (the idea
// of MuJoCo's mjv_updateScene): what the renderer draws and what the ground
// truth projects, as plain data built by pure functions. docs/rendering.md.
//
// Frames: world = the run's frame (mill axis along +z, y up, the mill spanning
// z in [0, length]); the mill parts are stored in the mill frame and turned by
// `mill_angle` about +z. Camera: on the axis at z = length + distance, looking
// along -z; camera frame x right, y down, z forward (so x_c = x, y_c = -y,
// z_c = camera_z - z). Pixel coordinates as the tracker's (docs/tracker.md): u
// right, v down, the centre of pixel (column i, row j) at (i, j).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "geometry/triangle_mesh.hpp"
#include "model/film_camera.hpp"

namespace millsim::render {

struct PinholeCamera {
  int width = 640, height = 480;  // px
  double fx = 500, fy = 500;      // px (focal length over pixel pitch)
  double cx = 319.5, cy = 239.5;  // px, principal point (pixel-centre convention)
  Vec3 position{0, 0, 1};         // m, world; looks along -z
  double znear = 0.05, zfar = 10;  // m, depth range drawn
};

// Pinhole camera on the mill axis at z = mill_length + distance, square pixels,
// principal point at the image centre, fx = (width / 2) / tan(hfov / 2).
PinholeCamera camera_from_hfov(int width, int height, double hfov_rad, double distance, double mill_length);

// The horizontal field of view at which a circle of radius `frame_radius` at
// depth `distance` fills the shorter image side with a 5 % margin each side.
double framing_hfov(int width, int height, double frame_radius, double distance);

// World point -> camera frame (x right, y down, z forward, m).
Vec3 world_to_camera(const PinholeCamera& cam, const Vec3& p);

struct Projection {
  double u = 0, v = 0;  // px
  double depth = 0;     // m, along the viewing direction (z_c)
};
// u = fx x_c / z_c + cx, v = fy y_c / z_c + cy. depth <= 0 means behind the camera.
Projection project(const PinholeCamera& cam, const Vec3& p);

enum class PartKind { shell, back, front, other };

struct MillPart {
  std::string name;
  PartKind kind = PartKind::other;
  std::shared_ptr<const TriangleMesh> mesh;  // mill frame, metres
};

enum class BodyShape { sphere, cylinder };

struct SceneBody {
  BodyShape shape = BodyShape::sphere;
  Vec3 position = Vec3::Zero();       // m, world
  Quat orientation = Quat::Identity();  // body -> world
  double radius = 0, length = 0;      // m; length is the full cylinder length along body y
  bool instrumented = false;
  std::string name;
};

// A flat coloured disc stuck on an instrumented body: for a sphere a cap
// centred on the body's +z pole, for a cylinder a disc centred on the +y end
// face. The lab's two patch colours alternate over the instrumented bodies, so
// that each has its own (thesis 3.2.4): blue, then fluorescent yellow.
enum class MarkerColour { blue, yellow };
struct Marker {
  int body = -1;          // index into FrameScene::bodies
  std::string name;       // the body's name
  Vec3 centre_body;       // m, body frame: the point the ground truth reports
  Vec3 normal_body;       // unit, body frame, outward
  double radius = 0;      // m, 0.6 x body radius
  MarkerColour colour = MarkerColour::blue;
};

struct FrameScene {
  double t = 0;           // s
  int sample = 0;         // output sample index
  double mill_angle = 0;  // rad about +z
  double mill_radius = 0.762, mill_length = 0.1016;  // m
  std::vector<MillPart> parts;
  std::vector<SceneBody> bodies;
  std::vector<Marker> markers;
  PinholeCamera camera;
};

// Marker of a body as this project defines it (radius 0.6 x body radius);
// `nth` counts the instrumented bodies before it and picks the colour.
Marker make_marker(const SceneBody& b, int index, int nth = 0);
// The tracker's hue window (degrees) for a marker colour.
std::array<double, 2> marker_hue_window(MarkerColour c);
// Marker centre and outward normal in the world.
Vec3 marker_centre_world(const FrameScene& s, const Marker& m);
Vec3 marker_normal_world(const FrameScene& s, const Marker& m);

// Everything of a run file the scene needs, read once.
struct RunData {
  std::string file;
  std::vector<double> time;         // [T]
  std::vector<double> mill_angle;   // [T]
  double mill_radius = 0, mill_length = 0;
  std::vector<std::string> names, shapes;
  std::vector<double> radius, length, instrumented;  // [N]
  std::vector<double> position;     // [T, N, 3]
  std::vector<double> orientation;  // [T, N, 4] w, x, y, z
  std::vector<MillPart> parts;      // loaded through the run's resolved scene
  FilmCameraSpec camera;            // the scene's [camera] (defaults for runs without one)
  std::size_t samples() const { return time.size(); }
  std::size_t bodies() const { return names.size(); }
};

// Reads the run and its mill meshes (root attribute `scene`: mill.parts[].mesh,
// relative to the folder of attribute `scene_path`, times mill.scale).
// Throws InputError naming the file when something is missing.
RunData read_run(const std::string& file);

// Parts of a resolved scene's TOML text: names, mesh paths resolved against
// base_dir, kinds from the names ("shell", "back", "front") or materials.
struct PartSpec {
  std::string name, mesh, material;
  double scale = 1;
};
std::vector<PartSpec> parse_mill_parts(const std::string& toml_text, const std::string& base_dir,
                                       const std::string& source_name);
PartKind part_kind(const std::string& name, const std::string& material);
// The resolved scene's [camera] table; its defaults where a key is absent.
FilmCameraSpec parse_film_camera(const std::string& toml_text, const std::string& source_name);

// The scene at output sample `sample` (0-based), with the given camera.
FrameScene build_frame_scene(const RunData& run, std::size_t sample, const PinholeCamera& cam);

// The scene at time t, between output samples: positions and the mill angle
// interpolated linearly, orientations by slerp. A camera frame rarely falls on
// an output sample (30 Hz against about 100 Hz), and motion blur needs states
// inside one exposure. t is clamped to the run's time span; `sample` is the
// output sample at or before t.
FrameScene build_frame_scene_at(const RunData& run, double t, const PinholeCamera& cam);

}  // namespace millsim::render
