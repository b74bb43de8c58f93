// Collision geometry fitted to triangle meshes: see mesh_fit.hpp.
#include "mesh_fit.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace handplan::mesh_fit {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

int to_int(std::size_t n) { return static_cast<int>(n); }

// ---- Inventor tokenizer ---------------------------------------------------------
// Tokens: words and numbers, the brackets { } [ ], and quoted strings; commas
// and '#' comments separate tokens.
class Tokenizer {
 public:
  Tokenizer(std::string text, std::string name) : text_(std::move(text)), name_(std::move(name)) {}

  // Next token into `tok` (quoted strings without their quotes); false at the end.
  bool next(std::string& tok, bool* quoted = nullptr) {
    if (quoted != nullptr) *quoted = false;
    const std::size_t n = text_.size();
    while (pos_ < n) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == ',') {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < n && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
    if (pos_ >= n) return false;
    const char c = text_[pos_];
    if (c == '{' || c == '}' || c == '[' || c == ']') {
      tok.assign(1, c);
      ++pos_;
      return true;
    }
    if (c == '"') {
      const std::size_t end = text_.find('"', pos_ + 1);
      if (end == std::string::npos) error("unterminated string");
      tok = text_.substr(pos_ + 1, end - pos_ - 1);
      pos_ = end + 1;
      if (quoted != nullptr) *quoted = true;
      return true;
    }
    const std::size_t start = pos_;
    while (pos_ < n) {
      const char d = text_[pos_];
      if (d == ' ' || d == '\t' || d == '\r' || d == '\n' || d == ',' || d == '#' || d == '{' || d == '}' ||
          d == '[' || d == ']' || d == '"')
        break;
      ++pos_;
    }
    tok = text_.substr(start, pos_ - start);
    return true;
  }

  void expect(const char* what) {
    std::string tok;
    if (!next(tok) || tok != what) error(std::string("expected '") + what + "'");
  }

  double number() {
    std::string tok;
    if (!next(tok)) error("expected a number, found the end of the file");
    return to_number(tok);
  }

  double to_number(const std::string& tok) const {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || end != tok.c_str() + tok.size() || !std::isfinite(v))
      error("expected a number, found '" + tok + "'");
    return v;
  }

  [[noreturn]] void error(const std::string& what) const {
    fail(name_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  std::string text_;
  std::string name_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

std::string read_text(std::istream& in) {
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::ifstream open_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path + ": cannot open");
  return in;
}

// ---- small geometry ---------------------------------------------------------------

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Principal axes of a point set (columns, by decreasing variance).
Mat3 principal_axes(const std::vector<Vec3>& pts) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  Mat3 axes;
  for (int k = 0; k < 3; ++k) axes.col(k) = es.eigenvectors().col(2 - k);
  return axes;
}

double extent_scale(const std::vector<Vec3>& pts) {
  double s = 0.0;
  for (const Vec3& p : pts) s = std::max(s, p.cwiseAbs().maxCoeff());
  return std::max(s, 1e-300);
}

// ---- quickhull --------------------------------------------------------------------
// A point set without a solid hull (fewer than 4 points, coincident, collinear
// or coplanar, or numerical trouble) is an outcome, not an error: error()
// names it, and the callers that need a solid decide what it means.
class QuickHull {
 public:
  explicit QuickHull(const std::vector<Vec3>& pts) : p_(pts) {
    if (pts.size() < 4) {
      error_ = "convex hull: fewer than 4 points";
      return;
    }
    double spread = 0.0;
    for (const Vec3& q : pts) spread = std::max(spread, (q - pts[0]).cwiseAbs().maxCoeff());
    eps_ = 1e-9 * std::max(extent_scale(pts), spread);
    error_ = build();
  }

  // Why the points have no solid hull; null when they have one.
  const char* error() const { return error_; }

  Polytope result() const {
    std::map<int, int> index;  // input index -> output index, ascending
    for (const Face& f : faces_)
      if (f.alive)
        for (int v : f.v) index.emplace(v, 0);
    Polytope out;
    for (auto& [in, o] : index) {
      o = to_int(out.vertices.size());
      out.vertices.push_back(p_[static_cast<std::size_t>(in)]);
    }
    for (const Face& f : faces_)
      if (f.alive) out.faces.push_back({index.at(f.v[0]), index.at(f.v[1]), index.at(f.v[2])});
    return out;
  }

 private:
  struct Face {
    std::array<int, 3> v{};
    std::array<int, 3> nbr{{-1, -1, -1}};  // face across edge v[i] -> v[i+1]
    Vec3 n = Vec3::Zero();
    double d = 0.0;
    std::vector<int> outside;
    bool alive = true;
    int visible_mark = 0;
    int tested_mark = 0;
  };

  const Vec3& pt(int i) const { return p_[static_cast<std::size_t>(i)]; }
  Face& face(int i) { return faces_[static_cast<std::size_t>(i)]; }
  double dist(int f, int i) const { return faces_[static_cast<std::size_t>(f)].n.dot(pt(i)) - faces_[static_cast<std::size_t>(f)].d; }

  // The new face's index, or -1 when its three points are collinear.
  int add_face(int a, int b, int c) {
    Face f;
    f.v = {a, b, c};
    const Vec3 n = (pt(b) - pt(a)).cross(pt(c) - pt(a));
    const double len = n.norm();
    if (!(len > 0.0)) return -1;
    f.n = n / len;
    f.d = f.n.dot((pt(a) + pt(b) + pt(c)) / 3.0);
    faces_.push_back(std::move(f));
    return to_int(faces_.size()) - 1;
  }

  // Four points spanning a solid, or why there are none.
  const char* initial_simplex(std::array<int, 4>& s) {
    const int n = to_int(p_.size());
    std::array<int, 6> ext{};
    for (int k = 0; k < 3; ++k) {
      int lo = 0, hi = 0;
      for (int i = 1; i < n; ++i) {
        if (pt(i)[k] < pt(lo)[k]) lo = i;
        if (pt(i)[k] > pt(hi)[k]) hi = i;
      }
      ext[static_cast<std::size_t>(2 * k)] = lo;
      ext[static_cast<std::size_t>(2 * k + 1)] = hi;
    }
    double best = -1.0;
    for (int a : ext)
      for (int b : ext) {
        const double d = (pt(a) - pt(b)).squaredNorm();
        if (d > best) {
          best = d;
          s[0] = a;
          s[1] = b;
        }
      }
    if (std::sqrt(best) <= eps_) return "convex hull: all points coincide";
    const Vec3 u = (pt(s[1]) - pt(s[0])).normalized();
    best = -1.0;
    for (int i = 0; i < n; ++i) {
      const Vec3 w = pt(i) - pt(s[0]);
      const double d = (w - u * u.dot(w)).squaredNorm();
      if (d > best) {
        best = d;
        s[2] = i;
      }
    }
    if (std::sqrt(best) <= eps_) return "convex hull: points are collinear";
    const Vec3 nrm = (pt(s[1]) - pt(s[0])).cross(pt(s[2]) - pt(s[0])).normalized();
    best = -1.0;
    for (int i = 0; i < n; ++i) {
      const double d = std::abs(nrm.dot(pt(i) - pt(s[0])));
      if (d > best) {
        best = d;
        s[3] = i;
      }
    }
    if (best <= eps_) return "convex hull: points are coplanar";
    if (nrm.dot(pt(s[3]) - pt(s[0])) > 0.0) std::swap(s[1], s[2]);
    return nullptr;
  }

  void link(int f, int g) {
    // Sets the neighbours of faces f and g across their shared edge.
    Face& F = face(f);
    Face& G = face(g);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (F.v[static_cast<std::size_t>(i)] == G.v[static_cast<std::size_t>((j + 1) % 3)] &&
            F.v[static_cast<std::size_t>((i + 1) % 3)] == G.v[static_cast<std::size_t>(j)]) {
          F.nbr[static_cast<std::size_t>(i)] = g;
          G.nbr[static_cast<std::size_t>(j)] = f;
        }
  }

  static constexpr const char* kDegenerateFace = "convex hull: degenerate face";

  // Builds the hull; returns why it cannot (null when it did).
  const char* build() {
    std::array<int, 4> s{};
    if (const char* why = initial_simplex(s)) return why;
    const int f0 = add_face(s[0], s[1], s[2]);
    if (f0 < 0) return kDegenerateFace;
    const int f1 = add_face(s[0], s[3], s[1]);
    if (f1 < 0) return kDegenerateFace;
    const int f2 = add_face(s[1], s[3], s[2]);
    if (f2 < 0) return kDegenerateFace;
    const int f3 = add_face(s[2], s[3], s[0]);
    if (f3 < 0) return kDegenerateFace;
    const std::array<int, 4> init{{f0, f1, f2, f3}};
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = i + 1; j < 4; ++j) link(init[i], init[j]);
    const int n = to_int(p_.size());
    for (int i = 0; i < n; ++i) {
      if (i == s[0] || i == s[1] || i == s[2] || i == s[3]) continue;
      for (int f : init)
        if (dist(f, i) > eps_) {
          face(f).outside.push_back(i);
          break;
        }
    }
    for (std::size_t fi = 0; fi < faces_.size(); ++fi) {
      if (faces_[fi].alive && !faces_[fi].outside.empty()) {
        if (const char* why = add_point(to_int(fi))) return why;
      }
    }
    return nullptr;
  }

  // Adds the farthest point outside face `start`; returns why it cannot (null when it did).
  const char* add_point(int start) {
    int eye = -1;
    double far = -1.0;
    for (int i : face(start).outside) {
      const double d = dist(start, i);
      if (d > far) {
        far = d;
        eye = i;
      }
    }
    ++mark_;
    std::vector<int> visible{start};
    face(start).visible_mark = mark_;
    face(start).tested_mark = mark_;
    for (std::size_t k = 0; k < visible.size(); ++k) {
      for (int e = 0; e < 3; ++e) {
        const int nb = face(visible[k]).nbr[static_cast<std::size_t>(e)];
        if (face(nb).tested_mark == mark_) continue;
        face(nb).tested_mark = mark_;
        if (dist(nb, eye) > eps_) {
          face(nb).visible_mark = mark_;
          visible.push_back(nb);
        }
      }
    }
    struct Edge {
      int a, b, across;
    };
    std::vector<Edge> horizon;
    for (int f : visible)
      for (std::size_t e = 0; e < 3; ++e) {
        const int nb = face(f).nbr[e];
        if (face(nb).visible_mark != mark_) horizon.push_back({face(f).v[e], face(f).v[(e + 1) % 3], nb});
      }
    std::unordered_map<int, int> by_start, by_end;
    std::vector<int> created;
    for (const Edge& h : horizon) {
      const int nf = add_face(h.a, h.b, eye);
      if (nf < 0) return kDegenerateFace;
      created.push_back(nf);
      face(nf).nbr[0] = h.across;
      Face& across = face(h.across);
      for (std::size_t j = 0; j < 3; ++j)
        if (across.v[j] == h.b && across.v[(j + 1) % 3] == h.a) across.nbr[j] = nf;
      if (!by_start.emplace(h.a, nf).second || !by_end.emplace(h.b, nf).second)
        return "convex hull: horizon is not a simple loop (numerical trouble)";
    }
    for (int nf : created) {
      Face& F = face(nf);
      const auto s = by_start.find(F.v[1]);
      const auto e = by_end.find(F.v[0]);
      if (s == by_start.end() || e == by_end.end()) return "convex hull: open horizon (numerical trouble)";
      F.nbr[1] = s->second;
      F.nbr[2] = e->second;
    }
    std::vector<int> orphans;
    for (int f : visible) {
      Face& V = face(f);
      for (int i : V.outside)
        if (i != eye) orphans.push_back(i);
      V.alive = false;
      std::vector<int>().swap(V.outside);
    }
    for (int i : orphans)
      for (int nf : created)
        if (dist(nf, i) > eps_) {
          face(nf).outside.push_back(i);
          break;
        }
    return nullptr;
  }

  const std::vector<Vec3>& p_;
  const char* error_ = nullptr;
  double eps_ = 0.0;
  std::vector<Face> faces_;
  int mark_ = 0;
};

// ---- minimum enclosing circle (Welzl, iterative) ------------------------------------
using Vec2 = Eigen::Vector2d;

struct Circle {
  Vec2 c = Vec2::Zero();
  double r = 0.0;
  bool holds(const Vec2& p) const { return (p - c).norm() <= r * (1.0 + 1e-12) + 1e-15; }
};

Circle circle2(const Vec2& a, const Vec2& b) { return {(a + b) / 2.0, (a - b).norm() / 2.0}; }

Circle circle3(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) <= 1e-300) {  // collinear: the widest pair
    Circle best = circle2(a, b);
    for (const Circle& k : {circle2(a, c), circle2(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const Vec2 o((ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm()) / d,
               (ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d);
  return {a + o, o.norm()};
}

Circle min_enclosing_circle(const std::vector<Vec2>& p) {
  Circle c{p.front(), 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (c.holds(p[i])) continue;
    c = {p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (c.holds(p[j])) continue;
      c = circle2(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!c.holds(p[k])) c = circle3(p[i], p[j], p[k]);
    }
  }
  return c;
}

void orthonormal_basis(const Vec3& u, Vec3& e1, Vec3& e2) {
  const Vec3 t = std::abs(u.x()) < 0.6 ? Vec3::UnitX() : (std::abs(u.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ());
  e1 = u.cross(t).normalized();
  e2 = u.cross(e1);
}

// Decimal snap (the printed value reads back as the same double).
double snap(double x, double quantum) {
  const double q = std::round(x / quantum) * quantum;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, static_cast<int>(std::ceil(-std::log10(quantum)))), q);
  return std::strtod(buf, nullptr);
}

double snap_up(double x, double quantum) {
  double s = snap(std::ceil(x / quantum - 1e-9) * quantum, quantum);
  while (s < x) s = snap(s + quantum, quantum);
  return s;
}

Vec3 snap(const Vec3& v, double quantum) { return {snap(v.x(), quantum), snap(v.y(), quantum), snap(v.z(), quantum)}; }

// A polytope with its face planes, for many distance queries.
class PreparedHull {
 public:
  static constexpr double kNearPlane = 1e-9;  // m: well above rounding, far below any tolerance

  explicit PreparedHull(const Polytope& h) {
    for (const auto& f : h.faces) {
      Face g;
      g.a = h.vertices[static_cast<std::size_t>(f[0])];
      g.b = h.vertices[static_cast<std::size_t>(f[1])];
      g.c = h.vertices[static_cast<std::size_t>(f[2])];
      g.n = (g.b - g.a).cross(g.c - g.a).normalized();
      g.d = g.n.dot(g.a);
      faces_.push_back(g);
    }
  }

  // Exact distance (0 inside). The nearest boundary point of an outside
  // point lies on a face that has the point in front of its plane, so the
  // triangle test runs only on those faces, and on the faces it lies on
  // within rounding (a boundary point may be "in front" of a far face by 1e-18
  // and behind its own; any superset of the needed faces gives the exact minimum).
  double distance(const Vec3& q) const {
    double best = std::numeric_limits<double>::infinity();
    bool outside = false;
    for (const Face& f : faces_) {
      const double s = f.n.dot(q) - f.d;
      if (s > 0.0) outside = true;
      if (s > -kNearPlane) best = std::min(best, (q - closest_on_triangle(q, f.a, f.b, f.c)).squaredNorm());
    }
    return outside ? std::sqrt(best) : 0.0;
  }

  // Largest distance over pts (and its index), visiting them in `order` when
  // given; returns early, with a value above `bound`, as soon as one point is
  // farther than `bound`.
  double max_distance(const std::vector<Vec3>& pts, double bound = std::numeric_limits<double>::infinity(),
                      std::size_t* argmax = nullptr, const std::vector<std::size_t>* order = nullptr) const {
    double worst = 0.0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::size_t i = order != nullptr ? (*order)[k] : k;
      const double d = distance(pts[i]);
      if (d > worst) {
        worst = d;
        if (argmax != nullptr) *argmax = i;
        if (worst > bound) break;
      }
    }
    return worst;
  }

 private:
  struct Face {
    Vec3 a, b, c, n;
    double d = 0.0;
  };
  std::vector<Face> faces_;
};

double max_distance_outside(const Polytope& hull, const std::vector<Vec3>& pts) {
  return PreparedHull(hull).max_distance(pts);
}

}  // namespace

// ---- Inventor ---------------------------------------------------------------------

Mesh parse_iv_mesh(std::istream& in, const std::string& name) {
  Tokenizer t(read_text(in), name);
  static const std::set<std::string> refused = {"Transform", "Translation", "Rotation", "RotationXYZ",
                                                "Scale", "MatrixTransform", "ResetTransform", "Coordinate3",
                                                "Coordinate4", "File"};
  Mesh mesh;
  int base = -1, list_size = 0;
  std::map<std::string, std::string> defined;  // DEF name -> node type, so USE can be checked
  std::string tok;
  while (t.next(tok)) {
    if (tok == "DEF") {
      std::string def_name, type;
      if (!t.next(def_name) || !t.next(type)) t.error("DEF without a node");
      if (refused.count(type) != 0) t.error("unsupported node '" + type + "' in a mesh file (transforms are not applied)");
      defined[def_name] = type;
    } else if (tok == "USE") {
      std::string use_name;
      if (!t.next(use_name) || defined.count(use_name) == 0) t.error("USE of an unknown node '" + use_name + "'");
    } else if (tok == "vertex") {
      t.expect("[");
      base = to_int(mesh.vertices.size());
      std::vector<double> xyz;
      while (t.next(tok) && tok != "]") xyz.push_back(t.to_number(tok));
      if (tok != "]") t.error("unterminated vertex list");
      if (xyz.size() % 3 != 0) t.error("vertex list length is not a multiple of 3");
      for (std::size_t i = 0; i < xyz.size(); i += 3) mesh.vertices.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
      list_size = to_int(xyz.size() / 3);
      ++mesh.vertex_lists;
    } else if (tok == "coordIndex") {
      t.expect("[");
      if (base < 0) t.error("coordIndex before any vertex list");
      std::vector<int> strip;
      auto flush = [&]() {
        for (std::size_t k = 0; k + 2 < strip.size(); ++k) {
          std::array<int, 3> tri = (k % 2 == 0) ? std::array<int, 3>{strip[k], strip[k + 1], strip[k + 2]}
                                                : std::array<int, 3>{strip[k + 1], strip[k], strip[k + 2]};
          if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
          for (int& v : tri) v += base;
          mesh.triangles.push_back(tri);
        }
        strip.clear();
      };
      while (t.next(tok) && tok != "]") {
        const double v = t.to_number(tok);
        const int idx = static_cast<int>(v);
        if (static_cast<double>(idx) != v) t.error("coordIndex entry is not an integer: " + tok);
        if (idx == -1) {
          flush();
        } else {
          if (idx < 0 || idx >= list_size) t.error("coordIndex " + tok + " outside its vertex list");
          strip.push_back(idx);
        }
      }
      if (tok != "]") t.error("unterminated coordIndex");
      flush();
    } else if (refused.count(tok) != 0) {
      t.error("unsupported node '" + tok + "' in a mesh file (transforms are not applied)");
    }
  }
  if (mesh.vertices.empty()) fail(name + ": no vertices");
  return mesh;
}

Mesh read_iv_mesh(const std::string& path) {
  std::ifstream in = open_file(path);
  return parse_iv_mesh(in, path);
}

std::vector<FilePlacement> parse_iv_placements(std::istream& in, const std::string& name, double length_scale) {
  Tokenizer t(read_text(in), name);
  struct Node {
    std::string type;
    Pose saved;  // the transform before a Separator
  };
  std::vector<Node> stack;
  std::vector<FilePlacement> out;
  Pose current;
  std::string tok, prev;
  bool quoted = false;
  while (t.next(tok, &quoted)) {
    if (quoted) {
      if (!stack.empty() && stack.back().type == "File" && prev == "name") out.push_back({tok, current});
      prev.clear();
      continue;
    }
    if (tok == "{") {
      if (prev.empty()) t.error("'{' without a node type");
      if (prev == "Transform" || prev == "MatrixTransform" || prev == "Scale" || prev == "RotationXYZ" ||
          prev == "ResetTransform")
        t.error("unsupported transform node '" + prev + "'");
      stack.push_back({prev, current});
    } else if (tok == "}") {
      if (stack.empty()) t.error("unbalanced '}'");
      if (stack.back().type == "Separator" || stack.back().type == "TransformSeparator") current = stack.back().saved;
      stack.pop_back();
    } else if (tok == "USE") {
      t.error("USE is not supported");
    } else if (tok == "DEF") {
      t.next(tok);  // the name
      tok.clear();
    } else if (!stack.empty() && stack.back().type == "Rotation" && tok == "rotation") {
      Vec3 axis;
      for (int k = 0; k < 3; ++k) axis[k] = t.number();
      const double angle = t.number();
      if (axis.norm() == 0.0) t.error("rotation with a zero axis");
      current = current * Pose{axis_angle(axis, angle), Vec3::Zero()};
      tok.clear();
    } else if (!stack.empty() && stack.back().type == "Translation" && tok == "translation") {
      Vec3 tr;
      for (int k = 0; k < 3; ++k) tr[k] = t.number() * length_scale;
      current = current * Pose{Mat3::Identity(), tr};
      tok.clear();
    }
    prev = (tok == "{" || tok == "}") ? std::string() : tok;
  }
  if (!stack.empty()) t.error("unbalanced '{'");
  return out;
}

std::vector<FilePlacement> read_iv_placements(const std::string& path, double length_scale) {
  std::ifstream in = open_file(path);
  return parse_iv_placements(in, path, length_scale);
}

Mesh transformed(const Mesh& mesh, double scale, const Pose& pose) {
  Mesh out = mesh;
  for (Vec3& v : out.vertices) v = pose.apply(scale * v);
  return out;
}

// ---- polytopes ----------------------------------------------------------------------

Polytope convex_hull(const std::vector<Vec3>& points) {
  const QuickHull qh(points);
  if (qh.error() != nullptr) fail(qh.error());
  return qh.result();
}

std::optional<Polytope> solid_hull(const std::vector<Vec3>& points, std::string* why) {
  const QuickHull qh(points);
  if (qh.error() != nullptr) {
    if (why != nullptr) *why = qh.error();
    return std::nullopt;
  }
  return qh.result();
}

double distance_outside(const Polytope& hull, const Vec3& q) { return PreparedHull(hull).distance(q); }

double volume(const Polytope& hull) {
  double v = 0.0;
  for (const auto& f : hull.faces)
    v += hull.vertices[static_cast<std::size_t>(f[0])].dot(
        hull.vertices[static_cast<std::size_t>(f[1])].cross(hull.vertices[static_cast<std::size_t>(f[2])]));
  return v / 6.0;
}

double max_plane_violation(const Polytope& hull, const std::vector<Vec3>& points) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& f : hull.faces) {
    const Vec3& a = hull.vertices[static_cast<std::size_t>(f[0])];
    const Vec3 n = (hull.vertices[static_cast<std::size_t>(f[1])] - a)
                       .cross(hull.vertices[static_cast<std::size_t>(f[2])] - a)
                       .normalized();
    for (const Vec3& p : points) worst = std::max(worst, n.dot(p - a));
  }
  return worst;
}

bool is_closed(const Polytope& hull) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : hull.faces)
    for (std::size_t e = 0; e < 3; ++e) ++edges[{f[e], f[(e + 1) % 3]}];
  for (const auto& [e, count] : edges) {
    if (count != 1) return false;
    const auto opposite = edges.find({e.second, e.first});
    if (opposite == edges.end() || opposite->second != 1) return false;
  }
  return !hull.faces.empty();
}

// ---- reduction ----------------------------------------------------------------------

namespace {

// The reduction works on the full hull's vertices (the candidates: enough,
// since the distance to a convex set is convex) and on subsets of them, kept
// as indices into the candidates.
class HullReduction {
 public:
  explicit HullReduction(const std::vector<Vec3>& candidates) : cand_(candidates), order_(candidates.size()) {}

  const Vec3& candidate(int i) const { return cand_[static_cast<std::size_t>(i)]; }

  std::vector<Vec3> positions(const std::vector<int>& ids) const {
    std::vector<Vec3> v;
    for (int i : ids) v.push_back(candidate(i));
    return v;
  }

  // The extreme candidates along each principal axis, without repeats.
  std::vector<int> principal_extremes() const {
    std::vector<int> ids;
    const Mat3 axes = principal_axes(cand_);
    for (int k = 0; k < 3; ++k) {
      int lo = 0, hi = 0;
      for (int i = 1; i < to_int(cand_.size()); ++i) {
        const double s = axes.col(k).dot(candidate(i));
        if (s < axes.col(k).dot(candidate(lo))) lo = i;
        if (s > axes.col(k).dot(candidate(hi))) hi = i;
      }
      add_unique(ids, lo);
      add_unique(ids, hi);
    }
    return ids;
  }

  // Adds candidates off the plane of `ids` until they span a solid (the
  // extremes of a thin plate may be flat).
  void make_solid(std::vector<int>& ids) const {
    std::string why;
    while (!solid_hull(positions(ids), &why)) {
      if (ids.size() >= cand_.size()) fail(why);
      ids.push_back(farthest_off_plane(ids));
    }
  }

  // The hull of `ids`, which keeps only the ids that are its vertices; nullopt
  // (ids unchanged) when they are flat.
  std::optional<Polytope> hull_of(std::vector<int>& ids) const {
    std::optional<Polytope> h = solid_hull(positions(ids));
    if (!h) return h;
    std::vector<int> kept;
    for (int i : ids) {
      if (std::find(h->vertices.begin(), h->vertices.end(), candidate(i)) != h->vertices.end()) kept.push_back(i);
    }
    ids = kept;
    return h;
  }

  // Largest distance of a candidate outside conv(ids) (early out above
  // `bound`, its index in `far`); drops interior ids; infinite when the ids
  // are flat. After the removal of a vertex the points it held come
  // uncovered: with `focus` (that vertex) the candidates nearest to it are
  // visited first, so a bad removal fails fast.
  double max_distance(std::vector<int>& ids, double bound, std::size_t* far, const Vec3* focus = nullptr) {
    if (focus != nullptr) sort_order_by_distance_to(*focus);
    const std::optional<Polytope> h = hull_of(ids);
    if (!h) return std::numeric_limits<double>::infinity();
    return PreparedHull(*h).max_distance(cand_, bound, far, focus != nullptr ? &order_ : nullptr);
  }

  // Removes the id whose removal leaves the smallest largest distance; returns that distance.
  double remove_best(std::vector<int>& ids) {
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> best_ids = ids;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      std::vector<int> trial = without(ids, k);
      const double e = max_distance(trial, best, nullptr, &candidate(ids[k]));
      if (e < best) {
        best = e;
        best_ids = trial;
      }
    }
    ids = best_ids;
    return best;
  }

  // Moves single vertices to one of their candidate's nearest neighbours while
  // that lowers the total excess sum(max(0, d - target)) over the candidates:
  // unlike the largest distance, the excess also drops when one of several
  // equally bad places improves. Returns the largest distance reached.
  double relocate(std::vector<int>& ids, double target) {
    if (neighbours_.empty()) neighbours_ = nearest_neighbours();
    const int max_moves = 30 * to_int(ids.size());
    for (int move = 0; move <= max_moves; ++move) {
      const std::optional<Polytope> hull = hull_of(ids);
      if (!hull) return std::numeric_limits<double>::infinity();
      const std::size_t worst_point = score(PreparedHull(*hull));
      if (!any_above(target) || move == max_moves) return dist_[worst_point];
      if (!move_one_vertex(ids, candidate(to_int(worst_point)), target)) return dist_[worst_point];
    }
    return std::numeric_limits<double>::infinity();
  }

  static std::vector<int> without(const std::vector<int>& ids, std::size_t k) {
    std::vector<int> trial = ids;
    trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(k));
    return trial;
  }

  static void add_unique(std::vector<int>& ids, int i) {
    if (std::find(ids.begin(), ids.end(), i) == ids.end()) ids.push_back(i);
  }

 private:
  static constexpr std::size_t kNeighbours = 12;  // per candidate, the relocation targets
  static constexpr std::size_t kMovable = 8;      // vertices nearest the worst point tried per move
  static constexpr std::size_t kStar = 6;         // a vertex's faces reach about its kStar-th nearest fellow

  // The candidate farthest from the plane of `ids` (from their first point
  // when they are collinear), not yet among them.
  int farthest_off_plane(const std::vector<int>& ids) const {
    const std::vector<Vec3> s = positions(ids);
    Vec3 n = Vec3::Zero();
    for (std::size_t i = 2; i < s.size() && n.norm() == 0.0; ++i) n = (s[1] - s[0]).cross(s[i] - s[0]);
    int far = 0;
    double best = -1.0;
    for (int i = 0; i < to_int(cand_.size()); ++i) {
      const double d = n.norm() > 0.0 ? std::abs(n.normalized().dot(candidate(i) - s[0])) : (candidate(i) - s[0]).norm();
      if (d > best && std::find(ids.begin(), ids.end(), i) == ids.end()) {
        best = d;
        far = i;
      }
    }
    return far;
  }

  void sort_order_by_distance_to(const Vec3& focus) {
    std::vector<double> d2(cand_.size());
    for (std::size_t i = 0; i < cand_.size(); ++i) d2[i] = (cand_[i] - focus).squaredNorm();
    for (std::size_t i = 0; i < cand_.size(); ++i) order_[i] = i;
    std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return d2[a] < d2[b]; });
  }

  // Every candidate's kNeighbours nearest other candidates, nearest first.
  std::vector<std::vector<int>> nearest_neighbours() const {
    std::vector<std::vector<int>> table(cand_.size());
    std::vector<int> all(cand_.size());
    for (std::size_t i = 0; i < cand_.size(); ++i) all[i] = to_int(i);
    for (std::size_t i = 0; i < cand_.size(); ++i) {
      std::vector<int> o = all;
      const std::size_t m = std::min(kNeighbours + 1, o.size());
      std::partial_sort(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(m), o.end(), [&](int x, int y) {
        return (candidate(x) - cand_[i]).squaredNorm() < (candidate(y) - cand_[i]).squaredNorm();
      });
      for (std::size_t k = 0; k < m; ++k)
        if (o[k] != to_int(i)) table[i].push_back(o[k]);
    }
    return table;
  }

  // Every candidate's distance to `hull` into dist_; returns the farthest one.
  std::size_t score(const PreparedHull& hull) {
    dist_.resize(cand_.size());
    std::size_t worst_point = 0;
    for (std::size_t i = 0; i < cand_.size(); ++i) {
      dist_[i] = hull.distance(cand_[i]);
      if (dist_[i] > dist_[worst_point]) worst_point = i;
    }
    return worst_point;
  }

  bool any_above(double target) const {
    return std::any_of(dist_.begin(), dist_.end(), [&](double d) { return d > target; });
  }

  // One move: of the kMovable vertices nearest the worst point w, the first
  // that has a neighbour lowering the excess goes there. False when none does.
  bool move_one_vertex(std::vector<int>& ids, const Vec3& w, double target) const {
    std::vector<std::size_t> near(ids.size());
    for (std::size_t i = 0; i < near.size(); ++i) near[i] = i;
    const std::size_t movable = std::min(kMovable, near.size());
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(movable), near.end(),
                      [&](std::size_t x, std::size_t y) {
                        return (candidate(ids[x]) - w).squaredNorm() < (candidate(ids[y]) - w).squaredNorm();
                      });
    for (std::size_t a = 0; a < movable; ++a) {
      if (move_vertex(ids, near[a], target)) return true;
    }
    return false;
  }

  // Moves ids[slot] to the first of its candidate's neighbours (not already a
  // vertex) whose hull lowers the excess; false when none does.
  bool move_vertex(std::vector<int>& ids, std::size_t slot, double target) const {
    const Vec3 v = candidate(ids[slot]);
    const double reach = face_reach(ids, v);
    for (int c : neighbours_[static_cast<std::size_t>(ids[slot])]) {
      if (std::find(ids.begin(), ids.end(), c) != ids.end()) continue;
      std::vector<int> t = ids;
      t[slot] = c;
      const std::optional<Polytope> th = hull_of(t);
      if (!th) continue;
      if (lowers_excess(PreparedHull(*th), v, candidate(c), reach, target)) {
        ids = t;
        return true;
      }
    }
    return false;
  }

  // How far the faces at vertex v reach: 1.5 times the distance to its kStar-th nearest fellow vertex.
  double face_reach(const std::vector<int>& ids, const Vec3& v) const {
    std::vector<double> to_others;
    for (int u : ids) to_others.push_back((candidate(u) - v).norm());
    std::sort(to_others.begin(), to_others.end());
    return 1.5 * to_others[std::min(kStar, to_others.size() - 1)];
  }

  // A move from v to pc only changes distances near the two positions, so the
  // trial hull is scored on those points and on the current violators (dist_
  // holds the current distances).
  bool lowers_excess(const PreparedHull& trial, const Vec3& v, const Vec3& pc, double reach, double target) const {
    auto excess = [&](double d) { return d > target ? d - target : 0.0; };
    double before = 0.0, after = 0.0;
    for (std::size_t i = 0; i < cand_.size(); ++i) {
      const bool local = (cand_[i] - v).norm() <= reach || (cand_[i] - pc).norm() <= reach || dist_[i] > target;
      if (!local) continue;
      before += excess(dist_[i]);
      after += excess(trial.distance(cand_[i]));
    }
    return after < before - 1e-15;
  }

  const std::vector<Vec3>& cand_;
  std::vector<std::size_t> order_;             // the visiting order of max_distance with a focus
  std::vector<std::vector<int>> neighbours_;   // nearest_neighbours(), made at the first relocation
  std::vector<double> dist_;                   // the candidates' distances to the current hull (relocate)
};

// 1. Greedy growth: adds the farthest candidate until all are within the
// tolerance, allowed past the budget (up to growth_cap) so the steps below
// may still meet it. Returns the largest distance reached.
double grow(HullReduction& r, std::vector<int>& chosen, double tolerance, int growth_cap) {
  while (true) {
    std::size_t far = 0;
    const double worst = r.max_distance(chosen, std::numeric_limits<double>::infinity(), &far);
    if (worst <= tolerance || to_int(chosen.size()) >= growth_cap) return worst;
    const std::size_t before = chosen.size();
    HullReduction::add_unique(chosen, to_int(far));
    if (chosen.size() == before) fail("reduce_hull: the farthest point is already a vertex (numerical trouble)");
  }
}

// 2. Prune: drops every vertex the tolerance does not need (seeds first).
void prune(HullReduction& r, std::vector<int>& chosen, double tolerance) {
  std::size_t k = 0;
  while (k < chosen.size() && chosen.size() > 4) {
    std::vector<int> trial = HullReduction::without(chosen, k);
    if (r.max_distance(trial, tolerance, nullptr, &r.candidate(chosen[k])) <= tolerance)
      chosen = trial;
    else
      ++k;
  }
}

// 3. Remove and relocate: drops the least needed vertex, then moves single
// vertices to nearby candidates until the tolerance holds again with one
// vertex fewer; stops at the first failure. Farthest-point insertion leaves
// uneven gaps on round surfaces; this evens them out. (Not far above the
// budget: there it cannot rescue the piece, which gets cut.)
void exchange_vertices(HullReduction& r, std::vector<int>& chosen, int max_vertices, double tolerance) {
  while (chosen.size() > 4 && 2 * chosen.size() <= 3 * static_cast<std::size_t>(max_vertices)) {
    std::vector<int> trial = chosen;
    double e = r.remove_best(trial);
    if (e > tolerance) e = r.relocate(trial, tolerance);
    if (e > tolerance) return;
    chosen = trial;
  }
}

}  // namespace

ReducedHull reduce_hull(const std::vector<Vec3>& points, int max_vertices, double tolerance, bool exchange) {
  if (max_vertices < 4) fail("reduce_hull: max_vertices must be at least 4");
  const Polytope full = convex_hull(points);
  HullReduction r(full.vertices);
  std::vector<int> chosen = r.principal_extremes();
  r.make_solid(chosen);
  const int growth_cap = std::max(2 * max_vertices, max_vertices + 16);
  if (grow(r, chosen, tolerance, growth_cap) <= tolerance) {
    prune(r, chosen, tolerance);
    if (exchange) exchange_vertices(r, chosen, max_vertices, tolerance);
  }
  ReducedHull out;
  const Polytope h = convex_hull(r.positions(chosen));
  out.vertices = h.vertices;
  out.max_outside = max_distance_outside(h, points);
  out.within_tolerance = out.max_outside <= tolerance && to_int(out.vertices.size()) <= max_vertices;
  return out;
}

// ---- capsules -----------------------------------------------------------------------

ContainedHull contain_points(const std::vector<Vec3>& points, const std::vector<Vec3>& reduced, double quantum) {
  const Polytope base = convex_hull(reduced);
  const std::size_t n = base.vertices.size();
  // Unit face normals and, per vertex, the faces at it.
  std::vector<Vec3> normal(base.faces.size());
  std::vector<double> offset(base.faces.size());
  std::vector<std::vector<std::size_t>> faces_at(n);
  for (std::size_t f = 0; f < base.faces.size(); ++f) {
    const auto& t = base.faces[f];
    const Vec3& a = base.vertices[static_cast<std::size_t>(t[0])];
    normal[f] = (base.vertices[static_cast<std::size_t>(t[1])] - a).cross(base.vertices[static_cast<std::size_t>(t[2])] - a).normalized();
    offset[f] = normal[f].dot(a);
    for (int k = 0; k < 3; ++k) faces_at[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])].push_back(f);
  }
  // Vertex directions d with n_f . d >= 1 for every face f at the vertex (each
  // face moves out by at least t when the vertex moves by t d), short: cyclic
  // projections onto those half-spaces from 0 (an average of the normals would
  // lean toward the side with more faces and be long at a sharp edge).
  std::vector<Vec3> dir(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 d = Vec3::Zero();
    for (int sweep = 0; sweep < 200; ++sweep) {
      bool moved = false;
      for (std::size_t f : faces_at[i]) {
        const double gap = 1.0 - normal[f].dot(d);
        if (gap > 1e-9) {
          d += gap * normal[f];
          moved = true;
        }
      }
      if (!moved) break;
    }
    double least = 1.0;
    for (std::size_t f : faces_at[i]) least = std::min(least, normal[f].dot(d));
    dir[i] = least > 0.0 ? d / least : d;
  }
  // The first t: the largest excess of a point over a face plane (a lower bound).
  double t = quantum;
  for (const Vec3& p : points) {
    for (std::size_t f = 0; f < normal.size(); ++f) t = std::max(t, normal[f].dot(p) - offset[f]);
  }
  // Containing the points' own hull's vertices is containing every point.
  const Polytope own_hull = convex_hull(points);
  const std::vector<Vec3>& must = own_hull.vertices;
  const PreparedHull own(own_hull);
  std::vector<double> ti(n);
  auto grown_at = [&](const std::vector<double>& offsets) {
    std::vector<Vec3> g;
    for (std::size_t i = 0; i < n; ++i) g.push_back(snap(base.vertices[i] + (offsets[i] + 2.0 * quantum) * dir[i], quantum));
    return g;
  };
  auto contains = [&](const std::vector<double>& offsets) {
    return max_plane_violation(convex_hull(grown_at(offsets)), must) <= 0.0;
  };
  bool found = false;
  for (int round = 0; round < 200 && !found; ++round, t *= 1.1) {
    std::fill(ti.begin(), ti.end(), t);
    found = contains(ti);
  }
  if (!found) fail("fit: no containing hull found within 200 rounds");
  // Then each vertex, farthest out first, back in as far as containment allows
  // (bisection of its own offset): the margin is set by the worst vertex.
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<Vec3> now = grown_at(ti);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::vector<double> reach(n);
    for (std::size_t i = 0; i < n; ++i) reach[i] = own.distance(now[i]);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return reach[a] > reach[b]; });
    for (std::size_t i : order) {
      double lo = 0.0, hi = ti[i];
      for (int step = 0; step < 10; ++step) {
        const double mid = 0.5 * (lo + hi);
        std::vector<double> trial = ti;
        trial[i] = mid;
        if (contains(trial)) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      ti[i] = hi;
    }
  }
  ContainedHull out;
  const Polytope hull = convex_hull(grown_at(ti));
  if (max_plane_violation(hull, points) > 0.0) fail("fit: a point outside the containing hull");
  out.vertices = hull.vertices;
  out.offset = *std::max_element(ti.begin(), ti.end());
  out.margin = own.max_distance(out.vertices);
  return out;
}

double point_segment_distance(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? ab.dot(q - a) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (q - (a + t * ab)).norm();
}

double capsule_volume(const Capsule& c) {
  return M_PI * c.radius * c.radius * (c.p1 - c.p0).norm() + 4.0 / 3.0 * M_PI * c.radius * c.radius * c.radius;
}

Capsule bounding_capsule_along(const std::vector<Vec3>& points, const Vec3& axis) {
  if (points.empty()) fail("bounding_capsule: no points");
  const Vec3 u = axis.normalized();
  Vec3 e1, e2;
  orthonormal_basis(u, e1, e2);
  std::vector<Vec2> proj;
  for (const Vec3& p : points) proj.emplace_back(e1.dot(p), e2.dot(p));
  const Circle c = min_enclosing_circle(proj);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double s = u.dot(points[i]);
    const double rho2 = (proj[i] - c.c).squaredNorm();
    const double w = std::sqrt(std::max(0.0, c.r * c.r - rho2));
    lo = std::min(lo, s + w);  // the segment must start at or before s + w
    hi = std::max(hi, s - w);  // and end at or after s - w
  }
  if (lo > hi) lo = hi = (lo + hi) / 2.0;
  const Vec3 centre = c.c.x() * e1 + c.c.y() * e2;
  Capsule cap{centre + lo * u, centre + hi * u, c.r};
  for (const Vec3& p : points) cap.radius = std::max(cap.radius, point_segment_distance(p, cap.p0, cap.p1));
  return cap;
}

Capsule bounding_capsule(const std::vector<Vec3>& points, const std::vector<Vec3>& hint_axes) {
  std::vector<Vec3> starts = hint_axes;
  if (points.size() >= 2) {
    const Mat3 axes = principal_axes(points);
    for (int k = 0; k < 3; ++k) starts.push_back(axes.col(k));
  }
  const std::array<Vec3, 3> units{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (const Vec3& e : units) starts.push_back(e);
  Capsule best;
  double best_vol = std::numeric_limits<double>::infinity();
  for (const Vec3& s : starts) {
    // Pattern search on the sphere of directions from each start.
    Vec3 u = s.normalized();
    Capsule cap = bounding_capsule_along(points, u);
    double vol = capsule_volume(cap);
    for (double step = 0.2; step > 1e-4;) {
      Vec3 e1, e2;
      orthonormal_basis(u, e1, e2);
      bool moved = false;
      for (int k = 0; k < 8 && !moved; ++k) {
        const double a = k * M_PI / 4.0;
        const Vec3 v = (u + step * (std::cos(a) * e1 + std::sin(a) * e2)).normalized();
        const Capsule c = bounding_capsule_along(points, v);
        const double cv = capsule_volume(c);
        if (cv < vol * (1.0 - 1e-12)) {
          u = v;
          cap = c;
          vol = cv;
          moved = true;
        }
      }
      if (!moved) step /= 2.0;
    }
    if (vol < best_vol) {
      best_vol = vol;
      best = cap;
    }
  }
  return best;
}

// ---- splitting ----------------------------------------------------------------------

Split split_by_plane(const Mesh& mesh, const Vec3& normal, double offset) {
  Split out;
  out.normal = normal.normalized();
  out.offset = offset;
  std::vector<double> side;
  for (const Vec3& v : mesh.vertices) side.push_back(out.normal.dot(v) - offset);
  // Index maps of the original vertices and of the edge crossings, per part.
  std::vector<int> below_index(mesh.vertices.size(), -1), above_index(mesh.vertices.size(), -1);
  std::map<std::pair<int, int>, std::pair<int, int>> crossing;  // edge -> (below index, above index)
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (side[i] <= 0.0) {
      below_index[i] = to_int(out.below.vertices.size());
      out.below.vertices.push_back(mesh.vertices[i]);
    }
    if (side[i] >= 0.0) {
      above_index[i] = to_int(out.above.vertices.size());
      out.above.vertices.push_back(mesh.vertices[i]);
    }
  }
  // One crossing point per edge, computed from the ordered edge so both parts get the same point.
  auto cross = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = crossing.find(key);
    if (it == crossing.end()) {
      const double sa = side[static_cast<std::size_t>(key.first)], sb = side[static_cast<std::size_t>(key.second)];
      const Vec3& pa = mesh.vertices[static_cast<std::size_t>(key.first)];
      const Vec3& pb = mesh.vertices[static_cast<std::size_t>(key.second)];
      const Vec3 x = pa + (pb - pa) * (sa / (sa - sb));
      it = crossing.emplace(key, std::make_pair(to_int(out.below.vertices.size()), to_int(out.above.vertices.size()))).first;
      out.below.vertices.push_back(x);
      out.above.vertices.push_back(x);
    }
    return it->second;
  };
  // Sutherland-Hodgman of one triangle against one side (sign +1: keep side >= 0).
  auto clip = [&](const std::array<int, 3>& tri, double sign, Mesh& part, const std::vector<int>& index, bool above) {
    std::vector<int> poly;
    for (std::size_t e = 0; e < 3; ++e) {
      const int a = tri[e], b = tri[(e + 1) % 3];
      const double sa = sign * side[static_cast<std::size_t>(a)], sb = sign * side[static_cast<std::size_t>(b)];
      if (sa >= 0.0) poly.push_back(index[static_cast<std::size_t>(a)]);
      if ((sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0)) {
        const auto both = cross(a, b);
        poly.push_back(above ? both.second : both.first);
      }
    }
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      if (poly[0] != poly[k] && poly[k] != poly[k + 1] && poly[0] != poly[k + 1])
        part.triangles.push_back({poly[0], poly[k], poly[k + 1]});
  };
  for (const auto& tri : mesh.triangles) {
    clip(tri, -1.0, out.below, below_index, false);
    clip(tri, 1.0, out.above, above_index, true);
  }
  out.below.vertex_lists = out.above.vertex_lists = mesh.vertex_lists;
  return out;
}

namespace {

struct Cut {
  Vec3 normal;
  double offset;
  double volume;  // total hull volume of the two parts
};

// Every candidate cut with offsets at steps/20 of the extent for steps in [first, last].
std::vector<Cut> candidate_cuts(const Mesh& mesh, int first, int last) {
  std::vector<Vec3> normals;
  const Mat3 axes = principal_axes(mesh.vertices);
  for (int k = 0; k < 3; ++k) normals.push_back(axes.col(k));
  const std::array<Vec3, 3> units{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (const Vec3& e : units) normals.push_back(e);
  std::vector<Cut> cuts;
  for (const Vec3& n : normals) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& v : mesh.vertices) {
      lo = std::min(lo, n.dot(v));
      hi = std::max(hi, n.dot(v));
    }
    for (int q = first; q <= last; ++q) {
      const double offset = lo + (hi - lo) * q / 20.0;
      const Split sp = split_by_plane(mesh, n, offset);
      const std::optional<Polytope> below = solid_hull(sp.below.vertices);
      const std::optional<Polytope> above = solid_hull(sp.above.vertices);
      if (below && above) cuts.push_back({n, offset, volume(*below) + volume(*above)});  // else a flat or empty side
    }
  }
  if (cuts.empty()) fail("split: no plane cuts the mesh into two solid parts");
  std::stable_sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.volume < b.volume; });
  return cuts;
}

}  // namespace

SplitChoice best_split(const Mesh& mesh) {
  const std::vector<Cut> cuts = candidate_cuts(mesh, 1, 19);
  SplitChoice best;
  best.hull_volume_whole = volume(convex_hull(mesh.vertices));
  best.hull_volume_parts = cuts.front().volume;
  best.split = split_by_plane(mesh, cuts.front().normal, cuts.front().offset);
  return best;
}

SplitChoice best_budget_split(const Mesh& mesh, int max_vertices, double tolerance) {
  const std::vector<Cut> cuts = candidate_cuts(mesh, 6, 14);
  SplitChoice best;
  best.hull_volume_whole = volume(convex_hull(mesh.vertices));
  // Score: parts that fit the budget first (fewest further cuts), then the
  // smaller count of the larger part, then the least hull volume.
  std::pair<int, int> best_score{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  for (const Cut& c : cuts) {
    Split sp = split_by_plane(mesh, c.normal, c.offset);
    int need = 0, over = 0;
    for (const Mesh* part : {&sp.below, &sp.above}) {
      const ReducedHull r = reduce_hull(part->vertices, max_vertices, tolerance, false);
      const int k = r.max_outside <= tolerance ? to_int(r.vertices.size()) : 2 * max_vertices + 1;
      need = std::max(need, k);
      over += k > max_vertices ? 1 : 0;
    }
    const std::pair<int, int> score{over, need};
    if (score < best_score) {  // cuts come sorted by volume: ties keep the smaller one
      best_score = score;
      best.vertices_needed = need;
      best.hull_volume_parts = c.volume;
      best.split = std::move(sp);
    }
  }
  return best;
}

// ---- fit ------------------------------------------------------------------------------

MeshFit fit_mesh(const Mesh& mesh, const FitOptions& options) {
  if (options.max_vertices > kMaxHullVertices)
    fail("fit: max_vertices " + std::to_string(options.max_vertices) + " exceeds kMaxHullVertices " +
         std::to_string(kMaxHullVertices));
  MeshFit out;
  out.unsplit_hull_volume = volume(convex_hull(mesh.vertices));
  // Room for the snapping of the vertices to the output grid.
  const double reduce_tolerance = options.tolerance - 2.0 * options.quantum;
  std::vector<std::pair<Mesh, std::string>> todo{{mesh, "whole"}};  // pieces still to fit, and their names
  int pieces = 1;
  char line[256];
  while (!todo.empty()) {
    Mesh part = std::move(todo.back().first);
    const std::string name = todo.back().second;
    todo.pop_back();
    const bool may_split = pieces < options.max_pieces && !part.triangles.empty();
    std::optional<SplitChoice> choice;
    if (may_split) choice = best_split(part);
    const auto cut = [&](const std::string& why) {
      const Vec3& n = choice->split.normal;
      std::snprintf(line, sizeof line, "%s: cut at n=(%.3f %.3f %.3f) d=%.4f m (%s; saves %.1f%% of hull volume)",
                    name.c_str(), n.x(), n.y(), n.z(), choice->split.offset, why.c_str(), 100.0 * choice->gain());
      out.notes.push_back(line);
      ++pieces;
      todo.emplace_back(std::move(choice->split.above), name + "/above");
      todo.emplace_back(std::move(choice->split.below), name + "/below");
    };
    if (choice && choice->gain() >= options.min_split_gain) {
      cut("loose hull");
      continue;
    }
    const ReducedHull red = reduce_hull(part.vertices, options.max_vertices, reduce_tolerance);
    if (!red.within_tolerance) {
      if (choice) {
        choice = best_budget_split(part, options.max_vertices, reduce_tolerance);
        cut("over the vertex budget: " + std::to_string(red.vertices.size()) + " vertices; the larger part needs " +
            std::to_string(choice->vertices_needed));
        continue;
      }
      fail("fit: " + std::to_string(options.max_vertices) + " vertices cannot hold the mesh within " +
           std::to_string(options.tolerance * 1e3) + " mm (reached " + std::to_string(red.max_outside * 1e3) +
           " mm with " + std::to_string(red.vertices.size()) + " vertices) and no further cut is allowed");
    }
    if (choice) {
      std::snprintf(line, sizeof line, "%s: kept whole (best cut saves only %.1f%% of hull volume)", name.c_str(),
                    100.0 * choice->gain());
      out.notes.push_back(line);
    }
    FittedPiece piece;
    if (options.contain) {
      const ContainedHull grown = contain_points(part.vertices, red.vertices, options.quantum);
      piece.vertices = grown.vertices;
      piece.margin = grown.margin;
    } else {
      for (const Vec3& v : red.vertices) piece.vertices.push_back(snap(v, options.quantum));
    }
    const Polytope reduced = convex_hull(piece.vertices);
    piece.max_outside = max_distance_outside(reduced, part.vertices);
    if (piece.max_outside > options.tolerance) fail("fit: tolerance lost in snapping to the output grid");
    if (options.contain && max_plane_violation(reduced, part.vertices) > 0.0) fail("fit: a point outside the containing hull");
    Capsule cap = bounding_capsule(piece.vertices, options.axis_hints);
    cap.p0 = snap(cap.p0, options.quantum);
    cap.p1 = snap(cap.p1, options.quantum);
    double r = 0.0;
    for (const Vec3& v : piece.vertices) r = std::max(r, point_segment_distance(v, cap.p0, cap.p1));
    cap.radius = snap_up(r, options.quantum);
    piece.capsule = cap;
    const Polytope full = convex_hull(part.vertices);
    piece.input_vertices = to_int(part.vertices.size());
    piece.hull_vertices = to_int(full.vertices.size());
    piece.hull_volume = volume(full);
    piece.reduced_volume = volume(reduced);
    out.pieces.push_back(std::move(piece));
  }
  return out;
}

}  // namespace handplan::mesh_fit
