#include "cli/mesh_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "cli/signals.h"
#include "core/shapes.h"
#include "lightguide/design.h"
#include "lightguide/mesh_io.h"

namespace lg {
namespace {

struct mesh_options {
  std::string spec, out;
  bool detectors = false;
};

std::string vec_text(const json& v) {
  char b[128];
  std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g)", v[0].get<double>(), v[1].get<double>(),
                v[2].get<double>());
  return b;
}

int run_mesh(const mesh_options& o) {
  const std::string ext = std::filesystem::path(o.out).extension().string();
  if (ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw spec_error(o.out + ": the mesh file must end in .obj, .ply or .stl");
  {  // the target's folder must exist before a long load, not only after it
    const std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
      throw spec_error(o.out + ": its folder " + parent.string() + " does not exist");
  }
  const design d = load_design(o.spec);

  std::vector<named_mesh> parts;
  std::vector<triangle_mesh> detector_meshes;
  detector_meshes.reserve(d.scn->detectors().size());
  size_t triangles = 0;
  for (const scene_object& obj : d.scn->objects()) {
    parts.push_back({obj.id, &obj.mesh});
    triangles += obj.mesh.triangles.size();
  }
  if (o.detectors)
    for (const irradiance_detector& det : d.scn->detectors()) {
      triangle_mesh m = det.mesh();
      m.roles = {"detector"};
      triangles += m.triangles.size();
      detector_meshes.push_back(std::move(m));
      parts.push_back({det.id, &detector_meshes.back()});
    }

  // Written into a private folder made beside the target (mkdtemp: nobody can plant a link
  // there), under the target's name (CGAL picks the format by its extension), then renamed
  // over the target, which replaces a link there instead of following it.
  const std::filesystem::path out(o.out);
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec))
    throw spec_error(o.out + ": is a folder; -o names the mesh file to write");
  const std::filesystem::path parent = out.parent_path().empty() ? "." : out.parent_path();
  // From here a signal stops nothing half way: the file is written and renamed, then the
  // command exits 130 (no temporary folder is left behind by an exit in the middle).
  set_loading(false);
  std::string tmp_dir = (parent / ".lightguide-mesh-XXXXXX").string();
  if (::mkdtemp(tmp_dir.data()) == nullptr)
    throw spec_error(o.out + ": cannot write there: " + std::strerror(errno));
  const std::filesystem::path tmp = std::filesystem::path(tmp_dir) / out.filename();
  try {
    write_mesh_file(tmp.string(), parts);
    std::filesystem::rename(tmp, out);
  } catch (...) {
    std::filesystem::remove_all(tmp_dir, ec);
    throw;
  }
  std::filesystem::remove_all(tmp_dir, ec);
  if (interrupted().load()) {
    std::fprintf(stderr, "interrupted: %s was written\n", o.out.c_str());
    return 130;
  }

  std::printf("%s: %zu objects, %zu triangles -> %s%s\n", o.spec.c_str(), parts.size(), triangles,
              o.out.c_str(), ext == ".obj" ? " (groups id/role)" : "");
  for (const scene_object& obj : d.scn->objects()) {
    std::vector<size_t> count(obj.mesh.roles.size(), 0);
    for (uint16_t r : obj.mesh.face_role) ++count[r];
    std::string roles;
    for (size_t r = 0; r < count.size(); ++r)
      roles += " " + obj.mesh.roles[r] + ":" + std::to_string(count[r]);
    std::printf("  %-24s %8zu triangles %s%s\n", obj.id.c_str(), obj.mesh.triangles.size(),
                obj.medium >= 0 ? "solid " : "", roles.c_str());
  }
  // What the generators worked out (see "derived" in the resolved spec).
  const json geometry = d.resolved.value("geometry", json::array());
  for (const json& g : geometry) {
    if (!g.is_object() || !g.contains("derived")) continue;
    const json& dv = g["derived"];
    std::printf("  %s (%s):", g.value("id", std::string()).c_str(),
                g.value("type", std::string()).c_str());
    if (dv.contains("exit_center"))
      std::printf(" exit plane at %s, axis %s;", vec_text(dv["exit_center"]).c_str(),
                  vec_text(dv["exit_axis"]).c_str());
    if (dv.contains("hole_count")) std::printf(" %d holes;", dv["hole_count"].get<int>());
    if (dv.contains("prisms")) std::printf(" %d prisms;", dv["prisms"].get<int>());
    if (dv.contains("direct_half_angle_deg"))
      std::printf(" rim at %s, direct light within %.3g deg;", vec_text(dv["rim_center"]).c_str(),
                  dv["direct_half_angle_deg"].get<double>());
    for (const auto& [id, p] : dv["parts"].items())
      if (p.contains("volume_mm3"))
        std::printf(" %s volume %.6g mm^3, area %.6g mm^2;", id.c_str(),
                    p["volume_mm3"].get<double>(), p["area_mm2"].get<double>());
    std::printf("\n");
  }
  return 0;
}

}  // namespace

mesh_subcommand add_mesh_command(CLI::App& parent) {
  auto opts = std::make_shared<mesh_options>();
  CLI::App* app = parent.add_subcommand("mesh", "write the generated geometry as a mesh file");
  app->add_option("spec", opts->spec, "design spec (JSON)")->required();
  app->add_option("-o,--output", opts->out, "mesh file: .obj (groups per id/role), .ply or .stl")
      ->required();
  app->add_flag("--detectors", opts->detectors, "add the detector rectangles");
  return {app, [opts] { return run_mesh(*opts); }};
}

}  // namespace lg
