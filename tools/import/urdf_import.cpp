#include "urdf_import.hpp"

#include <tinyxml2.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <sys/stat.h>

#include "handplan/config/capacities.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "mesh_fit.hpp"
#include "mesh_io.hpp"
#include "robot_io.hpp"
#include "srdf.hpp"

namespace handplan::import {
namespace {

bool file_exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImportError(path + ": cannot read the " + what + " file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string fmt(double x, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

Pose pose_of(const urdf::Pose& p) {
  Pose out;
  out.R = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  out.t = Vec3(p.position.x, p.position.y, p.position.z);
  return out;
}

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// A name that fits the core's FixedName (kNameLength - 1 characters), unique
// among `used`: longer URDF names keep their head and get "~N".
std::string short_name(const std::string& full, std::set<std::string>& used) {
  const std::size_t cap = static_cast<std::size_t>(kNameLength - 1);
  std::string n = full.size() <= cap ? full : full.substr(0, cap);
  for (int k = 2; used.count(n) != 0; ++k) {
    const std::string suffix = "~" + std::to_string(k);
    n = full.substr(0, std::min(full.size(), cap - suffix.size())) + suffix;
  }
  used.insert(n);
  return n;
}

bool movable(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS || j.type == urdf::Joint::PRISMATIC;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

// The joint's motion at value x: a rotation about, or a translation along, its axis.
Pose joint_motion(const urdf::Joint& j, double x) {
  const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
  Pose m;
  if (j.type == urdf::Joint::PRISMATIC) {
    m.t = axis.normalized() * x;
  } else {
    m.R = axis_angle(axis, x);
  }
  return m;
}

struct Importer {
  const UrdfImportOptions& opt;
  UrdfImport out;
  std::string urdf_dir;
  urdf::ModelInterfaceSharedPtr model;
  Srdf srdf;
  bool have_srdf = false;
  std::string base, tip;
  std::vector<urdf::JointConstSharedPtr> chain;        // movable joints, base to tip
  std::map<std::string, int> chain_dof;                // joint name -> arm DOF index
  std::set<std::string> dropped;                       // links below the mount link
  std::map<std::string, std::string> frame_of_link;    // emitted link -> frame name
  std::set<std::string> geometry_links;                // emitted links with shapes
  std::set<std::string> used_frame_names, used_shape_names, used_dof_names;
  std::map<std::string, std::string> parent_frame;     // frame name -> its parent's (for the SAH pairs)
  nlohmann::json dofs = nlohmann::json::array();
  nlohmann::json frames = nlohmann::json::array();
  nlohmann::json shapes = nlohmann::json::array();
  std::string mount_frame;
  int frame_count = 0;

  explicit Importer(const UrdfImportOptions& o) : opt(o) {}

  void note(const std::string& line) { out.report.push_back(line); }
  [[noreturn]] void fail(const std::string& what, int code = kExitBadInput) const { throw ImportError(what, code); }
  std::string where_joint(const std::string& j) const { return opt.urdf + ": <joint name=\"" + j + "\">"; }
  std::string where_link(const std::string& l) const { return opt.urdf + ": <link name=\"" + l + "\">"; }

  void parse() {
    const std::string xml = read_text(opt.urdf, "URDF");
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
      fail(opt.urdf + ": malformed URDF (XML): line " + std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorStr());
    }
    // urdfdom refuses joint types it does not know (its message goes to stderr);
    // name the element here first.
    if (const auto* robot = doc.FirstChildElement("robot")) {
      for (const auto* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
        const char* type = j->Attribute("type");
        const std::string t = type != nullptr ? type : "";
        static const std::set<std::string> known{"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
        if (known.count(t) == 0) {
          fail(opt.urdf + ": line " + std::to_string(j->GetLineNum()) + ": <joint name=\"" +
               (j->Attribute("name") != nullptr ? j->Attribute("name") : "?") + "\">: unknown joint type '" + t + "'");
        }
      }
    } else {
      fail(opt.urdf + ": not a URDF file: no <robot> element at the top");
    }
    model = urdf::parseURDF(xml);
    if (!model) fail(opt.urdf + ": urdfdom refused the URDF (its message is printed above): a malformed <robot>");
    urdf_dir = dir_of(opt.urdf);
    if (!opt.srdf.empty()) {
      srdf = read_srdf(opt.srdf);
      have_srdf = true;
    }
  }

  void choose_chain() {
    base = opt.base.empty() ? model->getRoot()->name : opt.base;
    if (!model->getLink(base)) fail(opt.urdf + ": --base " + base + ": the URDF has no such link");
    tip = opt.tip;
    if (tip.empty()) {
      if (!have_srdf) fail(opt.urdf + ": no --tip and no --srdf: give the planned chain's tip link, or the SRDF whose <chain> group names it");
      std::vector<const SrdfGroup*> chains;
      std::string all;
      for (const auto& g : srdf.groups) {
        all += (all.empty() ? "" : ", ") + g.name + (g.has_chain ? " (chain)" : "");
        if (g.has_chain) chains.push_back(&g);
      }
      if (chains.size() != 1) {
        fail(opt.srdf + ": --tip is taken from the SRDF's only <chain> group, but it has " +
             std::to_string(chains.size()) + " (groups: " + (all.empty() ? "none" : all) + "); give --tip");
      }
      tip = chains[0]->chain_tip;
      note("tip link " + tip + ": the SRDF's chain group '" + chains[0]->name + "'");
    }
    if (!model->getLink(tip)) fail(opt.urdf + ": tip link '" + tip + "': the URDF has no such link");
    // The chain: from the tip up to the base.
    std::vector<urdf::JointConstSharedPtr> up;
    for (auto l = model->getLink(tip); l->name != base; l = l->getParent()) {
      if (!l->parent_joint || !l->getParent()) {
        fail(opt.urdf + ": tip link '" + tip + "' does not hang below the base link '" + base + "'");
      }
      up.push_back(l->parent_joint);
    }
    for (auto it = up.rbegin(); it != up.rend(); ++it) {
      const urdf::Joint& j = **it;
      if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR) {
        fail(where_joint(j.name) + ": type " + joint_type_name(j.type) + " is not supported (revolute, continuous, prismatic, fixed)");
      }
      if (!movable(j)) continue;
      if (j.mimic) fail(where_joint(j.name) + ": a mimic joint in the planned chain is not supported");
      chain_dof[j.name] = static_cast<int>(chain.size());
      chain.push_back(*it);
    }
    if (chain.empty()) fail(opt.urdf + ": the chain " + base + " .. " + tip + " has no movable joint");
    if (static_cast<int>(chain.size()) > kMaxArmJoints) {
      fail(opt.urdf + ": the chain " + base + " .. " + tip + " has " + std::to_string(chain.size()) +
               " movable joints, more than kMaxArmJoints (" + std::to_string(kMaxArmJoints) + ")",
           kExitCapacity);
    }
    note("chain " + base + " .. " + tip + ": " + std::to_string(chain.size()) + " joints");
    for (const auto& j : chain) {
      double lo = -M_PI, hi = M_PI;
      if (j->type == urdf::Joint::CONTINUOUS) {
        note("joint " + j->name + ": continuous, planned over -pi .. pi");
      } else {
        if (!j->limits) fail(where_joint(j->name) + ": a " + joint_type_name(j->type) + " joint needs <limit lower upper>");
        lo = j->limits->lower;
        hi = j->limits->upper;
        if (!(lo < hi)) fail(where_joint(j->name) + ": <limit>: lower " + fmt(lo, 6) + " is not below upper " + fmt(hi, 6));
      }
      nlohmann::json d = {{"name", short_name(j->name, used_dof_names)}, {"range", {lo, hi}}};
      if (d["name"] != j->name) d["urdf"] = j->name;
      dofs.push_back(d);
    }
  }

  // The value of a joint outside the chain.
  double fixed_value(const urdf::Joint& j) {
    if (const auto it = opt.joint_values.find(j.name); it != opt.joint_values.end()) return it->second;
    if (j.mimic) {
      const auto m = model->getJoint(j.mimic->joint_name);
      if (!m) fail(where_joint(j.name) + ": <mimic joint=\"" + j.mimic->joint_name + "\">: no such joint");
      return j.mimic->multiplier * fixed_value(*m) + j.mimic->offset;
    }
    double v = 0.0;
    if (j.limits && j.type != urdf::Joint::CONTINUOUS) v = std::min(std::max(0.0, j.limits->lower), j.limits->upper);
    return v;
  }

  void emit_frame(const std::string& link, const std::string& parent, const Pose& origin, const urdf::Joint* j) {
    if (++frame_count > kMaxFrames) {
      fail(opt.urdf + ": the robot needs more than kMaxFrames (" + std::to_string(kMaxFrames) +
               ") frames (links with geometry or a joint, below " + base + ")",
           kExitCapacity);
    }
    const std::string name = short_name(link, used_frame_names);
    frame_of_link[link] = name;
    nlohmann::json f = {{"name", name}};
    if (name != link) f["urdf"] = link;
    if (!parent.empty()) {
      f["parent"] = parent;
      parent_frame[name] = parent;
      nlohmann::json joint = {{"type", "fixed"}, {"xyz", vec_json(origin.t)}, {"rpy", vec_json(rpy_of(origin.R))}};
      if (j != nullptr) {
        joint["type"] = j->type == urdf::Joint::PRISMATIC ? "prismatic" : "revolute";
        joint["axis"] = vec_json(Vec3(j->axis.x, j->axis.y, j->axis.z));
        f["dof"] = dofs[static_cast<std::size_t>(chain_dof.at(j->name))]["name"];
      }
      f["joint"] = joint;
    }
    frames.push_back(f);
  }

  void walk(const urdf::LinkConstSharedPtr& link, const std::string& frame, const Pose& acc) {
    for (const auto& j : link->child_joints) {
      const std::string child = j->child_link_name;
      if (dropped.count(child) != 0) continue;
      const auto child_link = model->getLink(child);
      if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR || j->type == urdf::Joint::UNKNOWN) {
        fail(where_joint(j->name) + ": type " + joint_type_name(j->type) +
             " is not supported (revolute, continuous, prismatic, fixed)");
      }
      Pose origin = acc * pose_of(j->parent_to_joint_origin_transform);
      const bool on_chain = chain_dof.count(j->name) != 0;
      if (movable(*j) && !on_chain) {
        const double v = fixed_value(*j);
        origin = origin * joint_motion(*j, v);
        note("joint " + j->name + " (outside the chain): fixed at " + fmt(v, 6));
      }
      const bool geometry = !child_link->collision_array.empty() || child_link->collision;
      const bool keep = on_chain || geometry || child == tip || child == opt.mount_link;
      if (keep) {
        emit_frame(child, frame, origin, on_chain ? j.get() : nullptr);
        if (geometry) add_shapes(*child_link);
        if (child == opt.mount_link) mount_frame = frame_of_link[child];
        walk(child_link, frame_of_link[child], Pose{});
      } else {
        note("link " + child + ": no collision geometry, folded into " + frame);
        walk(child_link, frame, origin);
      }
    }
  }

  std::string resolve_mesh(const std::string& uri, const std::string& link) const {
    std::vector<std::string> tried;
    const std::string pkg = "package://";
    if (uri.compare(0, pkg.size(), pkg) == 0) {
      const std::string rest = uri.substr(pkg.size());
      const auto slash = rest.find('/');
      const std::string name = rest.substr(0, slash);
      const std::string inside = slash == std::string::npos ? std::string() : rest.substr(slash + 1);
      if (const auto it = opt.package_paths.find(name); it != opt.package_paths.end()) {
        tried.push_back(it->second + "/" + inside);
      } else {
        // Without --package-path: the package's folder beside the URDF, the URDF's
        // folder itself, or its parent (a ROS package's urdf/ folder).
        tried.push_back(urdf_dir + "/" + name + "/" + inside);
        tried.push_back(urdf_dir + "/" + inside);
        tried.push_back(urdf_dir + "/../" + inside);
      }
    } else if (uri.compare(0, 7, "file://") == 0) {
      tried.push_back(uri.substr(7));
    } else {
      tried.push_back(uri.empty() || uri[0] == '/' ? uri : urdf_dir + "/" + uri);
    }
    for (const auto& p : tried) {
      if (file_exists(p)) return p;
    }
    std::string list;
    for (const auto& p : tried) list += (list.empty() ? "" : ", ") + p;
    fail(where_link(link) + ": <mesh filename=\"" + uri + "\">: the mesh file is missing (looked for " + list + ")" +
         (uri.compare(0, pkg.size(), pkg) == 0 ? "; give --package-path NAME=DIR" : ""));
  }

  std::string shape_name(const std::string& frame, int index, int count) {
    const std::string n = count == 1 ? frame : frame + "#" + std::to_string(index);
    return short_name(n, used_shape_names);
  }

  void add_shapes(const urdf::Link& link) {
    std::vector<urdf::CollisionSharedPtr> cs = link.collision_array;
    if (cs.empty() && link.collision) cs.push_back(link.collision);
    const std::string frame = frame_of_link.at(link.name);
    geometry_links.insert(link.name);
    // Every collision element and every mesh piece is one shape.
    std::vector<nlohmann::json> made;
    for (const auto& c : cs) {
      const Pose o = pose_of(c->origin);
      const auto& g = c->geometry;
      if (!g) fail(where_link(link.name) + ": a <collision> without <geometry>");
      nlohmann::json s = {{"frame", frame}};
      if (g->type == urdf::Geometry::BOX) {
        const auto* b = static_cast<const urdf::Box*>(g.get());
        s["type"] = "box";
        s["size"] = {b->dim.x, b->dim.y, b->dim.z};
      } else if (g->type == urdf::Geometry::CYLINDER) {
        const auto* b = static_cast<const urdf::Cylinder*>(g.get());
        s["type"] = "cylinder";
        s["radius"] = b->radius;
        s["length"] = b->length;
      } else if (g->type == urdf::Geometry::SPHERE) {
        s["type"] = "sphere";
        s["radius"] = static_cast<const urdf::Sphere*>(g.get())->radius;
      } else if (g->type == urdf::Geometry::MESH) {
        const auto* m = static_cast<const urdf::Mesh*>(g.get());
        const std::string file = resolve_mesh(m->filename, link.name);
        mesh_fit::Mesh mesh = read_mesh(file);
        const Vec3 scale(m->scale.x, m->scale.y, m->scale.z);
        for (Vec3& v : mesh.vertices) v = o.apply(scale.cwiseProduct(v));  // into the link frame
        mesh_fit::FitOptions fo;
        fo.max_vertices = opt.max_vertices;
        fo.tolerance = opt.tolerance;
        fo.max_pieces = opt.max_pieces;
        fo.contain = true;
        // The tolerance grows (x1.15, up to 20 times) until the vertex budget holds
        // the mesh in max_pieces pieces: a coarser single hull grows out less
        // than pieces do at their cut rims.
        mesh_fit::MeshFit fit;
        for (int attempt = 0;; ++attempt) {
          try {
            fit = mesh_fit::fit_mesh(mesh, fo);
            break;
          } catch (const std::runtime_error& e) {
            if (attempt == 20) fail(where_link(link.name) + ": mesh " + file + ": " + e.what());
            fo.tolerance *= 1.15;
          }
        }
        double worst = 0.0;
        for (std::size_t k = 0; k < fit.pieces.size(); ++k) {
          const mesh_fit::FittedPiece& p = fit.pieces[k];
          nlohmann::json v = nlohmann::json::array();
          for (const Vec3& x : p.vertices) v.push_back(vec_json(x));
          nlohmann::json piece = {{"frame", frame},
                                  {"type", "convex"},
                                  {"vertices", v},
                                  {"bound", {{"p0", vec_json(p.capsule.p0)}, {"p1", vec_json(p.capsule.p1)}, {"radius", p.capsule.radius}}},
                                  {"margin", p.margin},
                                  {"source", m->filename + (fit.pieces.size() > 1 ? " piece " + std::to_string(k + 1) + " of " + std::to_string(fit.pieces.size()) : std::string())}};
          made.push_back(piece);
          worst = std::max(worst, p.margin);
        }
        std::size_t nv = 0;
        for (const auto& p : fit.pieces) nv += p.vertices.size();
        note("link " + link.name + ": " + m->filename + ": " + std::to_string(mesh.vertices.size()) + " vertices -> " +
             std::to_string(fit.pieces.size()) + " hull(s), " + std::to_string(nv) + " vertices (fit tolerance " +
             fmt(fo.tolerance * 1e3, 2) + " mm), every mesh vertex inside, margin at most " + fmt(worst * 1e3) + " mm");
        continue;
      } else {
        fail(where_link(link.name) + ": unknown collision geometry");
      }
      s["xyz"] = vec_json(o.t);
      s["rpy"] = vec_json(rpy_of(o.R));
      made.push_back(s);
    }
    for (std::size_t k = 0; k < made.size(); ++k) {
      nlohmann::json s = made[k];
      nlohmann::json named = {{"name", shape_name(frame, static_cast<int>(k), static_cast<int>(made.size()))}};
      named.update(s);
      shapes.push_back(named);
    }
    if (static_cast<int>(shapes.size()) > kMaxRobotShapes) {
      fail(opt.urdf + ": the robot needs more than kMaxRobotShapes (" + std::to_string(kMaxRobotShapes) +
               ") collision shapes (at link " + link.name + "); fewer pieces per mesh: --max-pieces",
           kExitCapacity);
    }
  }
};


// Every link below `link` (not itself).
void collect_below(const urdf::LinkConstSharedPtr& link, std::set<std::string>& out) {
  for (const auto& c : link->child_links) {
    out.insert(c->name);
    collect_below(c, out);
  }
}

// The SAH robot file's hand: the "palm" frame's transform from the flange
// (its `pre`) and everything below it, converted to radians.
struct SahHand {
  Pose flange_to_palm;
  nlohmann::json frames = nlohmann::json::array();   // below the palm (DH frames, radians)
  nlohmann::json dofs = nlohmann::json::array();     // the 13 hand DOF (radians)
  nlohmann::json pmd, fingertip, hand_geometry;
  std::vector<std::pair<std::string, std::string>> pairs;  // hand-internal allowed pairs
  double scene_padding = 0.0, self_padding = 0.0;
};

SahHand read_sah(const std::string& path, const std::string& output) {
  SahHand h;
  nlohmann::json doc;
  try {
    doc = io::read_json_file(path);
    io::load_robot(path);  // the file must be a valid robot of its own
  } catch (const io::LoadError& e) {
    throw ImportError(std::string("the SAH robot file failed to load: ") + e.what());
  }
  const double to_rad = doc.at("angle_unit") == "deg" ? M_PI / 180.0 : 1.0;
  const int arm = doc.at("arm_dofs").get<int>();
  const auto& frames = doc.at("frames");
  std::size_t palm = frames.size();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].at("name") == "palm") palm = i;
  }
  if (palm == frames.size()) throw ImportError(path + ": the SAH robot file has no 'palm' frame to mount");
  const auto& pf = frames[palm];
  if (pf.contains("pre")) {
    const auto& pre = pf.at("pre");
    const auto ax = pre.at("axis");
    h.flange_to_palm.R = axis_angle(Vec3(ax[0], ax[1], ax[2]), pre.at("angle").get<double>() * to_rad);
    const auto xyz = pre.at("xyz");
    h.flange_to_palm.t = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  std::set<std::string> hand{"palm"};
  for (std::size_t i = palm + 1; i < frames.size(); ++i) {
    nlohmann::json f = frames[i];
    if (!f.contains("parent") || hand.count(f.at("parent").get<std::string>()) == 0) {
      throw ImportError(path + ": frame '" + f.at("name").get<std::string>() + "' after the palm does not hang below it");
    }
    hand.insert(f.at("name").get<std::string>());
    if (f.contains("pre")) f["pre"]["angle"] = f["pre"]["angle"].get<double>() * to_rad;
    if (f.contains("dh")) {
      for (const char* k : {"alpha", "theta"}) {
        if (f["dh"].contains(k)) f["dh"][k] = f["dh"][k].get<double>() * to_rad;
      }
    }
    h.frames.push_back(f);
    h.pairs.emplace_back(f.at("parent").get<std::string>(), f.at("name").get<std::string>());
  }
  const auto& dofs = doc.at("dofs");
  for (std::size_t i = static_cast<std::size_t>(arm); i < dofs.size(); ++i) {
    nlohmann::json d = dofs[i];
    d["range"] = {d["range"][0].get<double>() * to_rad, d["range"][1].get<double>() * to_rad};
    h.dofs.push_back(d);
  }
  if (doc.contains("extra_allowed_collisions")) {
    for (const auto& p : doc.at("extra_allowed_collisions")) {
      if (hand.count(p[0].get<std::string>()) != 0 && hand.count(p[1].get<std::string>()) != 0) {
        h.pairs.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
      }
    }
  }
  h.pmd = doc.at("pmd");
  if (doc.contains("fingertip")) h.fingertip = doc.at("fingertip");
  // The hull file, relative to the output's folder.
  const auto& hg = doc.at("hand_geometry");
  const std::string geometry = dir_of(path) + "/" + hg.at("file").get<std::string>();
  char real_geometry[4096], real_out[4096];
  std::string rel = geometry;
  if (realpath(geometry.c_str(), real_geometry) != nullptr && realpath(dir_of(output).c_str(), real_out) != nullptr) {
    // Common prefix, then "../" per remaining folder of the output.
    const std::string a = real_geometry, b = std::string(real_out) + "/";
    std::size_t common = 0;
    for (std::size_t i = 0; i < a.size() && i < b.size() && a[i] == b[i]; ++i) {
      if (a[i] == '/') common = i + 1;
    }
    rel.clear();
    for (std::size_t i = common; i < b.size(); ++i) {
      if (b[i] == '/') rel += "../";
    }
    rel += a.substr(common);
  }
  h.hand_geometry = {{"file", rel}, {"links", hg.at("links")}};
  h.scene_padding = doc.value("scene_padding", 0.0);
  h.self_padding = doc.value("self_padding", 0.0);
  return h;
}

// The largest speed (m per normalized unit, Euclidean over the DOF) of any
// point of the robot's shapes, over seeded random configurations: finite
// differences of the forward kinematics per DOF, combined by Cauchy-Schwarz.
double point_speed(const RobotModel& robot, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::pair<int, Vec3>> points;  // frame, point in the frame
  for (int i = 0; i < robot.shape_count; ++i) {
    const RobotShape& s = robot.shapes[static_cast<std::size_t>(i)];
    if (s.shape.type == ShapeType::Convex) {
      for (int v = 0; v < s.shape.vertex_count; ++v) points.emplace_back(s.frame, s.shape.local.apply(s.shape.vertices[static_cast<std::size_t>(v)]));
    } else {
      for (const Vec3& end : {s.bound_p0, s.bound_p1}) {
        points.emplace_back(s.frame, end);
        for (int a = 0; a < 3; ++a) {
          points.emplace_back(s.frame, end + s.bound_radius * Vec3::Unit(a));
          points.emplace_back(s.frame, end - s.bound_radius * Vec3::Unit(a));
        }
      }
    }
  }
  constexpr double h = 1e-5;
  double worst = 0.0;
  FramePoses p0, p1;
  for (int sample = 0; sample < 300; ++sample) {
    DofVector q(robot.dof_count);
    for (int d = 0; d < robot.dof_count; ++d) q[d] = denormalize(robot.dofs[static_cast<std::size_t>(d)], rng.uniform());
    forward_kinematics(robot, q, p0);
    double sum = 0.0;
    for (int d = 0; d < robot.dof_count; ++d) {
      DofVector q1 = q;
      const DofModel& m = robot.dofs[static_cast<std::size_t>(d)];
      q1[d] += h * (m.upper - m.lower);
      forward_kinematics(robot, q1, p1);
      double speed = 0.0;
      for (const auto& [f, x] : points) {
        const auto fi = static_cast<std::size_t>(f);
        speed = std::max(speed, (p1.world[fi].apply(x) - p0.world[fi].apply(x)).norm() / h);
      }
      sum += speed * speed;
    }
    worst = std::max(worst, std::sqrt(sum));
  }
  return worst;
}

}  // namespace

Vec3 rpy_of(const Mat3& R) {
  // atan2 throughout: asin(-R20) loses half the digits near pitch = +-pi/2
  // (UR5's and many other URDFs' joints sit exactly there).
  const double cp = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cp);
  if (cp > 1e-12) return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
  return Vec3(0.0, pitch, std::atan2(-R(0, 1), R(1, 1)));
}

void write_json_atomically(const nlohmann::json& doc, const std::string& path,
                           const std::function<void(const std::string& tmp)>& check) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp);
    if (!f) throw ImportError(path + ": cannot write the output file (its folder is missing or not writable)");
    f << doc.dump(1) << "\n";
    if (!f) {
      std::remove(tmp.c_str());
      throw ImportError(path + ": writing the output failed");
    }
  }
  try {
    if (check) check(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw ImportError(path + ": cannot rename the finished output into place");
  }
}

UrdfImport import_urdf(const UrdfImportOptions& opt) {
  Importer im(opt);
  im.parse();
  im.choose_chain();
  const bool sah = !opt.mount_link.empty();
  SahHand hand;
  if (sah) {
    const auto mount = im.model->getLink(opt.mount_link);
    if (!mount) im.fail(opt.urdf + ": --mount-sah " + opt.mount_link + ": the URDF has no such link");
    collect_below(mount, im.dropped);
    std::string list;
    for (const auto& l : im.dropped) list += (list.empty() ? "" : ", ") + l;
    im.note("the SAH replaces what hangs below " + opt.mount_link + (list.empty() ? std::string(": nothing") : ": " + list));
    hand = read_sah(opt.sah_robot, opt.output.empty() ? std::string("./robot.json") : opt.output);
  }
  // The base link is the world frame; the tree below it, parents first.
  im.emit_frame(im.base, "", Pose{}, nullptr);
  const auto base_link = im.model->getLink(im.base);
  if (!base_link->collision_array.empty() || base_link->collision) im.add_shapes(*base_link);
  if (im.base == opt.mount_link) im.mount_frame = im.frame_of_link[im.base];
  im.walk(base_link, im.frame_of_link[im.base], Pose{});
  if (sah && im.mount_frame.empty()) im.fail(opt.urdf + ": --mount-sah " + opt.mount_link + ": the link is not below the base " + im.base);

  // Self-collision exemptions: the SRDF's pairs (MoveIt checks every other pair).
  nlohmann::json pairs = nlohmann::json::array();
  std::set<std::pair<std::string, std::string>> seen;
  auto allow = [&](const std::string& a, const std::string& b) {
    const auto key = std::minmax(a, b);
    if (a == b || !seen.insert(key).second) return;
    pairs.push_back({a, b});
  };
  int skipped = 0;
  if (im.have_srdf) {
    for (const SrdfPair& p : im.srdf.disabled) {
      for (const std::string* l : {&p.link1, &p.link2}) {
        if (!im.model->getLink(*l)) {
          im.fail(opt.srdf + ": line " + std::to_string(p.line) + ": <disable_collisions link1=\"" + p.link1 + "\" link2=\"" +
                  p.link2 + "\">: the URDF has no link '" + *l + "'");
        }
      }
      if (im.geometry_links.count(p.link1) == 0 || im.geometry_links.count(p.link2) == 0) {
        ++skipped;  // a link without shapes here (folded, dropped, outside the base's tree)
        continue;
      }
      allow(im.frame_of_link[p.link1], im.frame_of_link[p.link2]);
    }
    im.note("SRDF " + opt.srdf + ": " + std::to_string(pairs.size()) + " disabled pairs applied, " +
            std::to_string(skipped) + " name a link without shapes here");
  }
  nlohmann::json doc;
  doc["format"] = "handplan-robot/1";
  doc["name"] = opt.name.empty() ? im.model->getName() : opt.name;
  doc["description"] = "Imported from " + opt.urdf + (sah ? " with the SAH mounted at " + opt.mount_link : std::string()) +
                       " by handplan import-urdf";
  doc["length_unit"] = "m";
  doc["angle_unit"] = "rad";
  nlohmann::json dofs = im.dofs;
  nlohmann::json frames = im.frames;
  if (sah) {
    // The SAH's flange frame at the mount, the palm from the SAH robot file.
    const Vec3 r = opt.mount_rpy;
    const Pose mount{rpy(r.x(), r.y(), r.z()), opt.mount_xyz};
    const Pose palm = mount * hand.flange_to_palm;
    frames.push_back({{"name", "palm"},
                      {"parent", im.mount_frame},
                      {"joint", {{"type", "fixed"}, {"xyz", vec_json(palm.t)}, {"rpy", vec_json(rpy_of(palm.R))}}}});
    for (const auto& f : hand.frames) frames.push_back(f);
    for (const auto& d : hand.dofs) dofs.push_back(d);
    if (static_cast<int>(frames.size()) > kMaxFrames) {
      im.fail(opt.urdf + ": with the SAH the robot has " + std::to_string(frames.size()) + " frames, more than kMaxFrames (" +
                  std::to_string(kMaxFrames) + ")",
              kExitCapacity);
    }
    for (const auto& [a, b] : hand.pairs) allow(a, b);
    // The palm's flange sits on the arm's last moving body: exempt it from the
    // frames rigidly attached to that body, from the mount up to the first
    // frame with a joint (included).
    std::set<std::string> shaped, moving;
    for (const auto& s : im.shapes) shaped.insert(s.at("frame").get<std::string>());
    for (const auto& f : frames) {
      if (f.contains("dof")) moving.insert(f.at("name").get<std::string>());
    }
    for (std::string above = im.mount_frame; !above.empty();
         above = im.parent_frame.count(above) != 0 ? im.parent_frame[above] : std::string()) {
      if (shaped.count(above) != 0) {
        allow("palm", above);
        im.note("allowed: palm vs " + above + " (the SAH's flange on the arm's last body)");
      }
      if (moving.count(above) != 0) break;
    }
  }
  if (static_cast<int>(pairs.size()) > kMaxAllowedPairs) {
    im.fail(opt.urdf + ": " + std::to_string(pairs.size()) + " allowed pairs, more than kMaxAllowedPairs (" +
                std::to_string(kMaxAllowedPairs) + ")",
            kExitCapacity);
  }
  doc["dofs"] = dofs;
  doc["arm_dofs"] = im.chain.size();
  doc["hand_dofs"] = sah ? kHandDofs : 0;
  doc["frames"] = frames;
  if (sah && !hand.fingertip.is_null()) doc["fingertip"] = hand.fingertip;
  doc["shapes"] = im.shapes;
  if (sah) doc["hand_geometry"] = hand.hand_geometry;
  doc["extra_allowed_collisions_rationale"] =
      std::string(im.have_srdf ? "the SRDF's disable_collisions pairs" : "no SRDF given") +
      (sah ? "; the SAH's own pairs (parent-child frames, the proximal joints in their housings) and the palm on the arm's last body"
           : "");
  doc["extra_allowed_collisions"] = pairs;
  const double scene_padding = opt.scene_padding >= 0.0 ? opt.scene_padding : (sah ? hand.scene_padding : 0.002);
  const double self_padding = opt.self_padding >= 0.0 ? opt.self_padding : (sah ? hand.self_padding : 0.0);
  doc["scene_padding"] = scene_padding;
  doc["self_padding"] = self_padding;
  if (sah) doc["pmd"] = hand.pmd;

  // Planner defaults: an edge sample every 2 * scene_padding of the fastest
  // point's travel, so the padded shapes at the samples cover the motion
  // between them (docs/URDF.md); delta and rho scaled alike for the PMD planners.
  double edge = opt.edge_resolution;
  std::string why;
  if (!(edge > 0.0)) {
    const std::string tmp = (opt.output.empty() ? std::string("/tmp/handplan-import") : opt.output) + ".speed-" + std::to_string(::getpid());
    double speed = 0.0;
    write_json_atomically(doc, tmp, [&](const std::string& file) {
      std::unique_ptr<RobotModel> robot;
      try {
        robot = io::load_robot(file);
      } catch (const io::LoadError& e) {
        throw ImportError(std::string("the imported robot does not load (a bug of the importer): ") + e.what());
      }
      speed = point_speed(*robot, opt.seed);
    });
    std::remove(tmp.c_str());
    if (!(scene_padding > 0.0)) im.fail(opt.urdf + ": the planner defaults need a scene padding > 0, or give --edge-resolution");
    edge = 2.0 * scene_padding / speed;
    why = "a point of the robot moves at most " + fmt(speed, 2) + " m per normalized unit (" + std::to_string(300) +
          " seeded configurations); edge_resolution = 2 x scene_padding / that = " + fmt(edge, 6);
  } else {
    why = "edge_resolution as given (--edge-resolution)";
  }
  // Rounded down to 3 significant digits (a step never longer than derived).
  const double e10 = std::pow(10.0, std::floor(std::log10(edge)) - 2.0);
  edge = std::floor(edge / e10 + 1e-9) * e10;
  {
    char digits[32];
    std::snprintf(digits, sizeof digits, "%.3g", edge);  // the 3 digits as written, not floor's rounding
    edge = std::strtod(digits, nullptr);
  }
  nlohmann::json planner = {{"edge_resolution", edge}};
  const double scale = edge / 0.01;
  if (sah) {
    planner["delta"] = 0.04 * scale;
    planner["rho"] = 0.05 * scale;
  }
  doc["planner_rationale"] = why + (sah ? "; delta and rho scaled by it against the paper's 0.01 as well" : "");
  doc["planner"] = planner;
  im.note("planner defaults: " + why);
  doc["provenance"] = "handplan import-urdf of " + opt.urdf + (opt.srdf.empty() ? std::string() : " and " + opt.srdf) +
                      ": hull tolerance " + fmt(opt.tolerance * 1e3, 2) + " mm, at most " + std::to_string(opt.max_vertices) +
                      " vertices and " + std::to_string(opt.max_pieces) + " pieces per mesh";
  im.out.robot = doc;
  return std::move(im.out);
}

}  // namespace handplan::import
