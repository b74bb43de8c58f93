#include "visual_meshes.hpp"

#include <filesystem>
#include <map>

#include "json_reader.hpp"
#include "mesh_fit.hpp"

namespace handplan::view {

VisualMeshes load_visual_meshes(const RobotModel& robot, const io::RobotInfo& info) {
  VisualMeshes out;
  if (info.visual_meshes.is_null()) return out;
  out.declared = true;
  namespace fs = std::filesystem;
  io::JsonObject v(info.visual_meshes, info.path, "visual_meshes");
  v.string_or("note", "");
  const fs::path base = fs::path(info.path).parent_path();
  out.dir = (base / v.string("dir")).lexically_normal().string();
  const std::string format = v.string_or("format", "iv");
  if (format != "iv") v.fail("format", "\"iv\" (Open Inventor text meshes)");
  const double scale = v.number_or("scale", 1.0);
  if (!(scale > 0.0)) v.fail("scale", "a positive length scale (mesh units to metres)");
  const std::string placements = v.string_or("placements", "");
  io::JsonObject links = v.object("links");
  std::vector<std::pair<int, std::string>> wanted;
  for (auto it = links.json().begin(); it != links.json().end(); ++it) {
    const int frame = find_frame(robot, it.key().c_str());
    if (frame < 0) links.fail(it.key(), "a frame name as key; '" + it.key() + "' is not a frame");
    wanted.emplace_back(frame, links.string(it.key()));
  }
  v.reject_unknown_keys();
  if (!fs::is_directory(out.dir)) {
    out.missing_reason = "the meshes folder " + out.dir + " does not exist";
    return out;
  }
  std::map<std::string, Pose> placed;
  if (!placements.empty()) {
    const std::string file = (fs::path(out.dir) / placements).lexically_normal().string();
    try {
      for (const auto& p : mesh_fit::read_iv_placements(file, scale)) placed[p.file] = p.pose;
    } catch (const std::exception& e) {
      throw io::LoadError(info.path + ": key 'visual_meshes.placements': " + e.what());
    }
  }
  std::map<std::string, int> index;
  for (const auto& [frame, file] : wanted) {
    auto it = index.find(file);
    if (it == index.end()) {
      mesh_fit::Mesh mesh;
      try {
        const auto p = placed.find(file);
        mesh = mesh_fit::transformed(mesh_fit::read_iv_mesh((fs::path(out.dir) / file).string()), scale,
                                     p != placed.end() ? p->second : Pose{});
      } catch (const std::exception& e) {
        throw io::LoadError(info.path + ": key 'visual_meshes.links': " + e.what());
      }
      VisualMeshes::Mesh m;
      m.file = file;
      for (const Vec3& x : mesh.vertices) m.vertices.insert(m.vertices.end(), {x.x(), x.y(), x.z()});
      for (const auto& t : mesh.triangles) m.triangles.insert(m.triangles.end(), {t[0], t[1], t[2]});
      it = index.emplace(file, static_cast<int>(out.meshes.size())).first;
      out.meshes.push_back(std::move(m));
    }
    out.instances.push_back({frame, it->second});
  }
  out.available = true;
  return out;
}

}  // namespace handplan::view
