// `millsim mill-mesh`: writes the parametric lifter mill as the three STL
// parts a scene file references (shell with lifters, back wall, front wall).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "geometry/lifter_mill.hpp"
#include "geometry/stl_writer.hpp"

namespace millsim::apps {

void add_mill_mesh_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("mill-mesh", "Write the parametric lifter mill as STL (shell, back and front walls)");
  // Shared with the callback: the options write into it during parse.
  auto params = std::make_shared<LifterMillParams>();
  auto out_dir = std::make_shared<std::string>();
  cmd->add_option("--radius", params->inner_radius, "Inner shell radius [m]")->capture_default_str();
  cmd->add_option("--length", params->length, "Mill length along its axis [m]")->capture_default_str();
  cmd->add_option("--lifters", params->lifters, "Number of evenly spaced lifters [count], 0 for a smooth shell")
      ->capture_default_str();
  cmd->add_option("--height", params->lifter_height, "Lifter height, shell to apex [m]")->capture_default_str();
  cmd->add_option("--base", params->lifter_base, "Lifter base, arc length between its feet [m]")
      ->capture_default_str();
  cmd->add_option("--angle", params->lifter_angle_deg,
                  "Leading-face angle from the inward radial at its foot [deg]; 0 = radial face")
      ->capture_default_str();
  cmd->add_option("--segments", params->segments, "Facets around the shell and end walls [count], at least 12")
      ->capture_default_str();
  cmd->add_option("--first-lifter", params->first_lifter_deg,
                  "Polar angle of the first lifter's leading foot, from +x toward +y [deg]")
      ->capture_default_str();
  cmd->add_flag("--fan-walls", params->fan_walls,
                "End walls as fans of --segments slivers from the axis, as CAD tools export them (default: a grid)");
  cmd->add_option("--out", *out_dir, "Output directory [path]; gets shell.stl, back.stl, front.stl")->required();

  cmd->callback([params, out_dir] {
    const MillParts parts = make_lifter_mill(*params);
    std::filesystem::create_directories(*out_dir);
    const std::pair<const char*, const TriangleMesh*> files[] = {
        {"shell", &parts.shell}, {"back", &parts.back}, {"front", &parts.front}};
    for (const auto& [name, mesh] : files) {
      const std::string path = (std::filesystem::path(*out_dir) / (std::string(name) + ".stl")).string();
      write_stl(*mesh, path, std::string("lifter mill ") + name);
      std::printf("%s: %zu triangles\n", path.c_str(), mesh->triangles.size());
    }
  });
}

}  // namespace millsim::apps
