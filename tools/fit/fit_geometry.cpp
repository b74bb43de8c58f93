// fit_geometry: collision geometry of the SAH hand fitted to Kautham's meshes.
// For every SAH-*.iv mesh: reduced convex hull(s) within a tolerance of every
// mesh vertex and a bounding capsule per hull, in the link frame (metres),
// written as handplan-geometry/1 JSON. The palm mesh is placed in the Palm
// link frame by the transforms of arm.iv. See docs/GEOMETRY_FIT.md.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mesh_fit.hpp"

namespace fs = std::filesystem;
namespace mf = handplan::mesh_fit;
using handplan::Vec3;

namespace {

std::string num(double x) { return nlohmann::json(x).dump(); }

std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

std::string box(const std::vector<Vec3>& pts, double scale) {
  Vec3 lo = pts.front(), hi = pts.front();
  for (const Vec3& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo *= scale;
  hi *= scale;
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.1f %.1f %.1f)->(%.1f %.1f %.1f)", lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  return buf;
}

std::string round_mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", metres * 1e3);
  return buf;
}

// The expected mesh -> link-frame mapping (the robot file makes the real one).
const char* const kLinksNote =
    "  \"links\": {\n"
    "    \"SAH-finger-base\": \"every *_abduction frame (Kautham Thumb-Base, Index-Base, Mid-Base, Ring-Base)\",\n"
    "    \"SAH-finger-phaprox\": \"every *_proximal frame\",\n"
    "    \"SAH-finger-phamed\": \"every *_medial frame\",\n"
    "    \"SAH-finger-phadist\": \"every *_distal frame\",\n"
    "    \"SAH-thumb-base-right\": \"thumb_rotation frame (Kautham Thumb)\",\n"
    "    \"SAH-palm-right\": \"palm frame (Kautham Palm link, arm.iv placement applied)\"\n"
    "  },\n";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fit reduced convex hulls and capsules to the SAH meshes (handplan-geometry/1 JSON)"};
  std::string meshes_dir, arm_iv, out_path;
  int max_vertices = 40;
  double tolerance_mm = 1.5;
  int max_pieces = 4;
  double split_gain = 0.25;
  app.add_option("--meshes", meshes_dir, "folder of SAH-*.iv meshes (mm)")->required();
  app.add_option("--arm-iv", arm_iv, "Kautham's arm.iv (places the palm mesh in the Palm link)")->required();
  app.add_option("--out", out_path, "output JSON")->required();
  app.add_option("--max-vertices", max_vertices, "vertex budget of one hull")->capture_default_str();
  app.add_option("--tolerance-mm", tolerance_mm, "no mesh vertex farther outside its hull (mm)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1.999));
  app.add_option("--max-pieces", max_pieces, "convex pieces allowed per mesh")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  app.add_option("--split-gain", split_gain, "split when it saves this fraction of hull volume")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    mf::FitOptions opt;
    opt.max_vertices = max_vertices;
    opt.tolerance = tolerance_mm * 1e-3;
    opt.max_pieces = max_pieces;
    opt.min_split_gain = split_gain;

    std::map<std::string, handplan::Pose> placement;  // by file name
    for (const mf::FilePlacement& p : mf::read_iv_placements(arm_iv, 1e-3)) placement[p.file] = p.pose;

    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(meshes_dir))
      if (e.path().extension() == ".iv" && e.path().filename().string().rfind("SAH-", 0) == 0) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error(meshes_dir + ": no SAH-*.iv meshes");

    std::ostringstream body;
    std::printf("pieces: input points, full hull vertices, kept vertices, max outside, capsule radius and length, "
                "hull volumes\n");
    for (std::size_t fi = 0; fi < files.size(); ++fi) {
      const std::string stem = files[fi].stem().string();
      const std::string fname = files[fi].filename().string();
      const auto placed = placement.find(fname);
      const handplan::Pose pose = placed != placement.end() ? placed->second : handplan::Pose{};
      const mf::Mesh raw = mf::read_iv_mesh(files[fi].string());
      const mf::Mesh mesh = mf::transformed(raw, 1e-3, pose);
      std::printf("%s: %zu vertices in %d lists, %zu triangles; bounding box (mm) in the mesh frame %s, in the link frame %s\n",
                  stem.c_str(), raw.vertices.size(), raw.vertex_lists, raw.triangles.size(), box(raw.vertices, 1.0).c_str(),
                  box(mesh.vertices, 1e3).c_str());
      const mf::MeshFit fit = mf::fit_mesh(mesh, opt);
      for (const std::string& note : fit.notes) std::printf("  %s\n", note.c_str());

      body << "    \"" << stem << "\": [\n";
      for (std::size_t k = 0; k < fit.pieces.size(); ++k) {
        const mf::FittedPiece& p = fit.pieces[k];
        body << "      {\"input_vertices\": " << p.input_vertices << ", \"max_outside_mm\": " << round_mm(p.max_outside)
             << ",\n       \"capsule\": {\"p0\": " << vec(p.capsule.p0) << ", \"p1\": " << vec(p.capsule.p1)
             << ", \"radius\": " << num(p.capsule.radius) << "},\n       \"vertices\": [\n";
        for (std::size_t v = 0; v < p.vertices.size(); ++v)
          body << "         " << vec(p.vertices[v]) << (v + 1 < p.vertices.size() ? ",\n" : "\n");
        body << "       ]}" << (k + 1 < fit.pieces.size() ? ",\n" : "\n");
        std::printf("  %-24s %6d %5d %6zu %8.3f %7.2f %8.2f %8.2f %8.2f\n",
                    (stem + (fit.pieces.size() > 1 ? "#" + std::to_string(k) : "")).c_str(), p.input_vertices,
                    p.hull_vertices, p.vertices.size(), p.max_outside * 1e3, p.capsule.radius * 1e3,
                    (p.capsule.p1 - p.capsule.p0).norm() * 1e3, p.hull_volume * 1e6, p.reduced_volume * 1e6);
      }
      body << "    ]" << (fi + 1 < files.size() ? ",\n" : "\n");
      std::fflush(stdout);
    }

    std::ostringstream cmd;
    cmd << "fit_geometry --meshes " << meshes_dir << " --arm-iv " << arm_iv << " --out " << out_path
        << " --max-vertices " << max_vertices << " --tolerance-mm " << tolerance_mm << " --max-pieces " << max_pieces
        << " --split-gain " << split_gain;
    std::ostringstream doc;
    doc << "{\n  \"format\": \"handplan-geometry/1\",\n"
        << "  \"generated_by\": " << nlohmann::json(cmd.str()).dump() << ",\n"
        << "  \"source\": \"Kautham SAH meshes (github.com/iocroblab/kautham f4c0fef151a8df885276920c628e4dfb50761ff0, "
           "examples/robots/SAHand/SAH-*.iv, mm), palm placed by examples/robots/3DOFCylindric/arm.iv\",\n"
        << "  \"note\": \"Metres, link frames. Each piece: a reduced convex hull (a subset of the mesh's hull "
           "vertices, so it lies inside the mesh's hull; no mesh vertex is more than max_outside_mm outside it) and "
           "a capsule that holds the hull. A mesh's pieces together cover it.\",\n"
        << "  \"tolerance_mm\": " << num(tolerance_mm) << ",\n"
        << kLinksNote << "  \"meshes\": {\n"
        << body.str() << "  }\n}\n";
    if (!nlohmann::json::parse(doc.str()).is_object()) throw std::runtime_error("output does not read back");
    std::ofstream out(out_path);
    if (!out) throw std::runtime_error(out_path + ": cannot write");
    out << doc.str();
    if (!out) throw std::runtime_error(out_path + ": write failed");
    std::printf("wrote %s\n", out_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_geometry: %s\n", e.what());
    return 2;
  }
  return 0;
}
