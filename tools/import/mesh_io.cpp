#include "mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace handplan::import {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImportError(path + ": cannot read the mesh file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Vertices are shared by position: STL repeats them per triangle.
class VertexPool {
 public:
  explicit VertexPool(mesh_fit::Mesh& mesh) : mesh_(mesh) {}
  int add(const Vec3& v) {
    const auto key = std::make_tuple(v.x(), v.y(), v.z());
    const auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int i = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.push_back(v);
    index_.emplace(key, i);
    return i;
  }

 private:
  mesh_fit::Mesh& mesh_;
  std::map<std::tuple<double, double, double>, int> index_;
};

void finish(mesh_fit::Mesh& mesh, const std::string& path) {
  if (mesh.vertices.size() < 4) {
    throw ImportError(path + ": the mesh has " + std::to_string(mesh.vertices.size()) +
                      " distinct vertices; a collision mesh needs at least 4");
  }
  for (const Vec3& v : mesh.vertices) {
    if (!v.allFinite()) throw ImportError(path + ": the mesh has a vertex that is not a finite number");
  }
  mesh.vertex_lists = 1;
}

}  // namespace

mesh_fit::Mesh read_stl(const std::string& path) {
  const std::string data = read_all(path);
  mesh_fit::Mesh mesh;
  VertexPool pool(mesh);
  // Binary: an 80-byte header, a triangle count, 50 bytes per triangle. A file
  // whose size matches that is binary even if its header starts with "solid".
  if (data.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * count) {
      for (std::uint32_t t = 0; t < count; ++t) {
        const char* rec = data.data() + 84 + 50ull * t;
        std::array<int, 3> tri{};
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, rec + 12 + 12 * k, 12);
          tri[static_cast<std::size_t>(k)] = pool.add(Vec3(xyz[0], xyz[1], xyz[2]));
        }
        mesh.triangles.push_back(tri);
      }
      finish(mesh, path);
      return mesh;
    }
  }
  std::istringstream in(data);
  std::string word;
  if (!(in >> word) || lower(word) != "solid") {
    throw ImportError(path + ": not an STL file (neither binary, by its size, nor ASCII 'solid ...')");
  }
  std::array<int, 3> tri{};
  int corner = 0;
  int line_vertices = 0;
  while (in >> word) {
    if (lower(word) != "vertex") continue;
    double x, y, z;
    if (!(in >> x >> y >> z)) throw ImportError(path + ": a 'vertex' without three numbers (vertex " + std::to_string(line_vertices) + ")");
    ++line_vertices;
    tri[static_cast<std::size_t>(corner++)] = pool.add(Vec3(x, y, z));
    if (corner == 3) {
      mesh.triangles.push_back(tri);
      corner = 0;
    }
  }
  if (corner != 0) throw ImportError(path + ": the ASCII STL ends inside a facet (vertices not a multiple of 3)");
  finish(mesh, path);
  return mesh;
}

mesh_fit::Mesh read_obj(const std::string& path) {
  std::istringstream in(read_all(path));
  mesh_fit::Mesh mesh;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      double x, y, z;
      if (!(ls >> x >> y >> z)) throw ImportError(path + ": line " + std::to_string(line_no) + ": a vertex 'v' needs three numbers");
      mesh.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      // Corners "i", "i/t", "i//n", "i/t/n"; negative indices count from the end. Fans into triangles.
      std::vector<int> corners;
      std::string c;
      while (ls >> c) {
        const int i = std::atoi(c.substr(0, c.find('/')).c_str());
        const int n = static_cast<int>(mesh.vertices.size());
        const int idx = i > 0 ? i - 1 : n + i;
        if (i == 0 || idx < 0 || idx >= n) {
          throw ImportError(path + ": line " + std::to_string(line_no) + ": face corner '" + c + "' names no vertex");
        }
        corners.push_back(idx);
      }
      if (corners.size() < 3) throw ImportError(path + ": line " + std::to_string(line_no) + ": a face needs 3 corners");
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
    }
  }
  finish(mesh, path);
  return mesh;
}

mesh_fit::Mesh read_mesh(const std::string& path) {
  const std::string l = lower(path);
  auto ends = [&](const char* ext) { return l.size() >= std::strlen(ext) && l.compare(l.size() - std::strlen(ext), std::string::npos, ext) == 0; };
  if (ends(".stl")) return read_stl(path);
  if (ends(".obj")) return read_obj(path);
  throw ImportError(path + ": unsupported mesh format (STL and OBJ are read; convert COLLADA or other formats to STL)");
}

}  // namespace handplan::import
