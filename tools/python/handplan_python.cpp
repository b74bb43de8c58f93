// The Python module `handplan` (docs/PYTHON.md): robots and scenarios from
// files or built in Python, configuration checks, planning with any planner
// the CLI knows (tools/io/planner_names), paths as NumPy arrays,
// validation and the viewer's page. Host code over tools/io, tools/planning and tools/view:
// the core's statuses become Python exceptions here, at the binding's edge,
// with the messages the CLI prints.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "contact_text.hpp"
#include "handplan/planner/planning_space.hpp"
#include "result_io.hpp"
#include "planner_params_io.hpp"
#include "run_planner.hpp"
#include "scenario_io.hpp"
#include "validate_path.hpp"
#include "view_page.hpp"

namespace py = pybind11;
namespace io = handplan::io;
using handplan::DofVector;
using handplan::Status;

namespace {

// Python's exceptions for the core's statuses and the loaders' errors (held
// for the interpreter's lifetime: never released).
PyObject* g_error = nullptr;
PyObject* g_load_error = nullptr;
PyObject* g_planner_error = nullptr;
PyObject* g_capacity_error = nullptr;
PyObject* g_view_error = nullptr;

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

PyObject* new_exception(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("handplan.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.attr(name) = py::reinterpret_borrow<py::object>(type);
  return type;
}

py::array_t<double> matrix(const std::vector<DofVector>& rows, int cols) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(cols)});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int d = 0; d < cols; ++d) m(static_cast<py::ssize_t>(i), d) = rows[i][d];
  }
  return out;
}

py::array_t<double> vector(const DofVector& q) {
  py::array_t<double> out(static_cast<py::ssize_t>(q.size()));
  auto m = out.mutable_unchecked<1>();
  for (int d = 0; d < q.size(); ++d) m(d) = q[d];
  return out;
}

DofVector dof_vector(const py::handle& values, int dofs, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a || a.ndim() != 1 || a.shape(0) != dofs) {
    raise(PyExc_ValueError, std::string(what) + ": expected " + std::to_string(dofs) + " joint values (rad)");
  }
  DofVector q(dofs);
  for (int d = 0; d < dofs; ++d) q[d] = a.at(d);
  return q;
}

std::vector<DofVector> dof_rows(const py::handle& values, int dofs, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a || a.ndim() != 2 || a.shape(1) != dofs) {
    raise(PyExc_ValueError, std::string(what) + ": expected an array of shape (waypoints, " + std::to_string(dofs) +
                                ") of joint values (rad)");
  }
  std::vector<DofVector> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    DofVector q(dofs);
    for (int d = 0; d < dofs; ++d) q[d] = a.at(i, d);
    out.push_back(q);
  }
  return out;
}

nlohmann::json to_json(const py::handle& obj) {
  const py::object dumps = py::module_::import("json").attr("dumps");
  return nlohmann::json::parse(dumps(obj).cast<std::string>());
}

py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

py::object contact_object(const handplan::CollisionWorld& world, const handplan::Contact& c) {
  return from_json(handplan::contact_json(world, c));
}

// A robot file, loaded.
struct Robot {
  std::shared_ptr<handplan::RobotModel> model;
  io::RobotInfo info;
};

// The outcome of one planner run.
struct Plan {
  std::string planner, mode, status;
  std::uint64_t seed = 0;
  bool solved = false;
  int dimension = -1;
  long long nodes = 0, edges = 0, collision_checks = 0;
  double time_us = 0.0, path_length = 0.0;
  py::array_t<double> path;           // rad, one row per waypoint
  py::array_t<double> path_written;   // the scenario's angle unit, as the result JSON writes it
  std::string result_json;            // handplan plan --json's document
};

struct Validation {
  bool valid = true;
  int segment = -1;
  double t = 0.0;
  std::string reason;
  long samples = 0;
  py::object contact = py::none();
};

struct CheckResult {
  bool free = true;
  py::object contact = py::none();
};

class Scenario {
 public:
  explicit Scenario(io::ScenarioFile s) : s_(std::make_shared<io::ScenarioFile>(std::move(s))) {}

  const io::ScenarioFile& file() const { return *s_; }

  CheckResult check(const py::handle& q_in) {
    const DofVector q = dof_vector(q_in, s_->robot->dof_count, "check");
    if (!world_) {
      world_ = std::make_unique<handplan::CollisionWorld>();
      const Status st = world_->init(s_->robot.get(), s_->scene.get());
      if (st != Status::Ok) {
        world_.reset();
        raise(st == Status::CapacityExhausted ? g_capacity_error : g_planner_error,
              s_->path + ": the collision world rejected the robot/scene: " + handplan::status_name(st));
      }
    }
    handplan::Contact c;
    CheckResult r;
    r.free = world_->config_free(q, &c);
    r.contact = contact_object(*world_, c);
    return r;
  }

  Plan plan(const std::string& planner, py::object seed, py::object mode, py::object smoothing) {
    if (!io::known_planner(planner)) {
      raise(PyExc_ValueError, "planner: expected one of " + std::string(io::planner_names()) + ", got '" + planner + "'");
    }
    handplan::PlannerParams params = s_->params;
    if (!seed.is_none()) {
      const long long v = seed.cast<long long>();
      if (v < 0) raise(PyExc_ValueError, "seed: expected a non-negative integer");
      params.seed = static_cast<std::uint64_t>(v);
    }
    if (!mode.is_none()) {
      const std::string m = mode.cast<std::string>();
      if (!io::parse_edge_mode(m, params.mode)) raise(PyExc_ValueError, "mode: expected 'paper' or 'lazy', got '" + m + "'");
    }
    if (!smoothing.is_none()) params.smoothing = smoothing.cast<bool>();
    io::PlanRun& run = io::run_planner(*s_, planner, params);
    const Status st = run.result.status;
    if (handplan::is_error(st)) {
      raise(st == Status::CapacityExhausted ? g_capacity_error : g_planner_error,
            s_->path + ": " + io::explain_status(*s_, run));
    }
    const io::ResultMeta meta{planner, io::edge_mode_name(params.mode), params.seed,
                              run.time_us};
    const nlohmann::json doc = io::result_json(*s_, *run.world, run.result, meta);
    Plan p;
    p.planner = planner;
    p.mode = meta.mode;
    p.seed = params.seed;
    p.status = handplan::status_name(st);
    p.solved = run.result.solved;
    p.dimension = planner == "pmd" && run.result.solved ? run.result.dimension : -1;
    p.nodes = run.result.nodes;
    p.edges = run.result.edges;
    p.collision_checks = static_cast<long long>(run.result.collision_checks);
    p.time_us = run.time_us;
    p.path_length = run.result.path_length;
    p.result_json = doc.dump(2);
    // Joint values: the planner's waypoints mapped back, start and goal the scenario's own.
    const handplan::PlanningSpace space(s_->robot.get());
    std::vector<DofVector> rad, written;
    const int n = static_cast<int>(run.result.path.size());
    for (int i = 0; i < n; ++i) {
      DofVector q;
      space.to_joints(run.result.path[static_cast<std::size_t>(i)], q);
      if (i == 0) q = s_->start.q;
      if (i == n - 1) q = s_->goal.q;
      rad.push_back(q);
      // As result_json writes it (the ends as the file gives them).
      DofVector w(q.size());
      const auto& wp = doc["path"][static_cast<std::size_t>(i)];
      for (int d = 0; d < s_->robot->arm_dofs; ++d) w[d] = wp["arm"][static_cast<std::size_t>(d)].get<double>();
      for (int d = 0; d < s_->robot->hand_dofs; ++d) {  // none on an arm-only robot
        w[s_->robot->arm_dofs + d] = wp["hand"][static_cast<std::size_t>(d)].get<double>();
      }
      written.push_back(w);
    }
    p.path = matrix(rad, s_->robot->dof_count);
    p.path_written = matrix(written, s_->robot->dof_count);
    return p;
  }

  Validation validate(const py::handle& path_in, double resolution) {
    const std::vector<DofVector> path = dof_rows(path_in, s_->robot->dof_count, "validate");
    const double res = resolution > 0.0 ? resolution : io::default_validate_resolution(s_->robot_info);
    const io::PathCheck c = io::validate_path(*s_->robot, *s_->scene, path, res);
    Validation v;
    v.valid = c.valid;
    v.segment = c.bad_segment;
    v.t = c.bad_t;
    v.reason = c.reason;
    v.samples = c.samples;
    if (c.contact.kind != handplan::ContactKind::None) {
      auto world = std::make_unique<handplan::CollisionWorld>();
      world->init(s_->robot.get(), s_->scene.get());
      v.contact = contact_object(*world, c.contact);
    }
    return v;
  }

  void write_view(const std::string& out, py::object path_or_plan, py::object three_dir) {
    handplan::view::ViewRequest req;
    req.scenario = s_.get();
    if (!path_or_plan.is_none()) {
      if (py::isinstance<Plan>(path_or_plan)) {
        const Plan& p = path_or_plan.cast<const Plan&>();
        req.path = dof_rows(p.path, s_->robot->dof_count, "write_view");
        req.has_run = true;
        req.run = handplan::view::RunInfo{p.planner, p.mode, static_cast<long long>(p.seed), p.dimension, p.status,
                                         p.solved, ""};
      } else {
        req.path = dof_rows(path_or_plan, s_->robot->dof_count, "write_view");
      }
    }
    try {
      const std::string dir = handplan::view::find_three_dir(three_dir.is_none() ? "" : three_dir.cast<std::string>());
      handplan::view::write_page(out, handplan::view::view_data(req), dir);
    } catch (const handplan::view::ViewError& e) {
      raise(g_view_error, e.what());
    } catch (const io::LoadError& e) {
      raise(g_load_error, e.what());
    }
  }

 private:
  std::shared_ptr<io::ScenarioFile> s_;
  std::unique_ptr<handplan::CollisionWorld> world_;
};

Scenario load_scenario(const std::string& path) {
  try {
    return Scenario(io::load_scenario(path));
  } catch (const io::LoadError& e) {
    raise(g_load_error, e.what());
  }
}

// A scenario document built in Python: the file format's keys, with the
// obstacles as a list of dicts in the file's form.
Scenario make_scenario(const py::object& robot, const py::list& obstacles, const py::object& start,
                       const py::object& goal, const std::string& angles, const std::string& name,
                       const py::object& planner) {
  nlohmann::json doc;
  doc["format"] = "handplan-scenario/1";
  doc["name"] = name;
  doc["robot"] = py::isinstance<Robot>(robot) ? robot.cast<const Robot&>().info.path : robot.cast<std::string>();
  doc["angles"] = angles;
  doc["obstacles"] = to_json(obstacles);
  doc["start"] = to_json(start);
  doc["goal"] = to_json(goal);
  if (!planner.is_none()) doc["planner"] = to_json(planner);
  try {
    return Scenario(io::load_scenario_json(doc, "<python scenario '" + name + "'>", "."));
  } catch (const io::LoadError& e) {
    raise(g_load_error, e.what());
  }
}

Robot load_robot(const std::string& path) {
  Robot r;
  try {
    const std::string resolved = io::resolve_robot_path(path, ".");
    if (resolved.empty()) throw io::LoadError(path + ": neither a robot name in config/robots nor a robot file");
    r.model = std::shared_ptr<handplan::RobotModel>(io::load_robot(resolved, &r.info).release());
  } catch (const io::LoadError& e) {
    raise(g_load_error, e.what());
  }
  return r;
}

std::vector<std::string> dof_names(const handplan::RobotModel& m) {
  std::vector<std::string> out;
  for (int i = 0; i < m.dof_count; ++i) out.emplace_back(m.dofs[static_cast<std::size_t>(i)].name.c_str());
  return out;
}

}  // namespace

PYBIND11_MODULE(handplan, m) {
  m.doc() = "handplan: the heap-free PMD-subspace motion planner for anthropomorphic hands, from Python";

  g_error = new_exception(m, "Error", PyExc_RuntimeError, "Every handplan error");
  g_load_error = new_exception(m, "LoadError", g_error, "A robot or scenario file (or document) the loaders reject");
  g_planner_error = new_exception(m, "PlannerError", g_error,
                                  "The planner's error status (bad query, start or goal in collision, ...)");
  g_capacity_error = new_exception(m, "CapacityError", g_planner_error, "A fixed-capacity buffer was exhausted");
  g_view_error = new_exception(m, "ViewError", g_error, "The viewer's page could not be made (no three.js, ...)");

  m.def("planners", &io::planner_list, "The planner names plan() accepts (the handplan CLI's)");

  py::class_<Robot>(m, "Robot", "A robot file (handplan-robot/1), loaded")
      .def_property_readonly("name", [](const Robot& r) { return std::string(r.model->name.c_str()); })
      .def_property_readonly("path", [](const Robot& r) { return r.info.path; })
      .def_property_readonly("arm_dofs", [](const Robot& r) { return r.model->arm_dofs; })
      .def_property_readonly("dof_count", [](const Robot& r) { return r.model->dof_count; })
      .def_property_readonly("dof_names", [](const Robot& r) { return dof_names(*r.model); })
      .def_property_readonly("lower", [](const Robot& r) {
        DofVector v(r.model->dof_count);
        for (int i = 0; i < v.size(); ++i) v[i] = r.model->dofs[static_cast<std::size_t>(i)].lower;
        return vector(v);
      })
      .def_property_readonly("upper", [](const Robot& r) {
        DofVector v(r.model->dof_count);
        for (int i = 0; i < v.size(); ++i) v[i] = r.model->dofs[static_cast<std::size_t>(i)].upper;
        return vector(v);
      })
      .def("__repr__", [](const Robot& r) { return "<handplan.Robot " + std::string(r.model->name.c_str()) + ">"; });

  py::class_<CheckResult>(m, "CheckResult", "The verdict of one configuration check")
      .def_readonly("free", &CheckResult::free)
      .def_readonly("contact", &CheckResult::contact, "None, or {'kind': 'scene'|'self', 'a': name, 'b': name}")
      .def("__bool__", [](const CheckResult& c) { return c.free; })
      .def("__repr__", [](const CheckResult& c) {
        return std::string("<handplan.CheckResult ") + (c.free ? "free" : "in collision: " + py::str(c.contact).cast<std::string>()) + ">";
      });

  py::class_<Plan>(m, "Plan", "One planner run")
      .def_readonly("planner", &Plan::planner)
      .def_readonly("mode", &Plan::mode)
      .def_readonly("seed", &Plan::seed)
      .def_readonly("status", &Plan::status)
      .def_readonly("solved", &Plan::solved)
      .def_property_readonly("dimension", [](const Plan& p) { return p.dimension >= 0 ? py::object(py::int_(p.dimension)) : py::object(py::none()); })
      .def_readonly("nodes", &Plan::nodes)
      .def_readonly("edges", &Plan::edges)
      .def_readonly("collision_checks", &Plan::collision_checks)
      .def_readonly("time_us", &Plan::time_us)
      .def_readonly("path_length", &Plan::path_length)
      .def_readonly("path", &Plan::path, "waypoints x DOF, joint values in rad")
      .def_readonly("path_as_written", &Plan::path_written,
                    "waypoints x DOF in the scenario's angle unit, as `handplan plan --json` writes them")
      .def("result_json", [](const Plan& p) { return p.result_json; }, "handplan plan --json's document")
      .def("__repr__", [](const Plan& p) {
        return "<handplan.Plan " + p.planner + " seed " + std::to_string(p.seed) + ": " + p.status + ", " +
               std::to_string(p.path.shape(0)) + " waypoints>";
      });

  py::class_<Validation>(m, "Validation", "handplan validate's dense re-check of a path")
      .def_readonly("valid", &Validation::valid)
      .def_readonly("segment", &Validation::segment)
      .def_readonly("t", &Validation::t)
      .def_readonly("reason", &Validation::reason)
      .def_readonly("samples", &Validation::samples)
      .def_readonly("contact", &Validation::contact)
      .def("__bool__", [](const Validation& v) { return v.valid; })
      .def("__repr__", [](const Validation& v) {
        return std::string("<handplan.Validation ") + (v.valid ? "valid" : "invalid: " + v.reason) + ", " +
               std::to_string(v.samples) + " samples>";
      });

  py::class_<Scenario>(m, "Scenario", "A scenario (handplan-scenario/1): robot, obstacles, start, goal, planner block")
      .def_property_readonly("name", [](const Scenario& s) { return s.file().name; })
      .def_property_readonly("path", [](const Scenario& s) { return s.file().path; })
      .def_property_readonly("robot_name", [](const Scenario& s) { return std::string(s.file().robot->name.c_str()); })
      .def_property_readonly("dof_names", [](const Scenario& s) { return dof_names(*s.file().robot); })
      .def_property_readonly("obstacles", [](const Scenario& s) {
        std::vector<std::string> names;
        for (int i = 0; i < s.file().scene->count; ++i) names.emplace_back(s.file().scene->obstacles[static_cast<std::size_t>(i)].name.c_str());
        return names;
      })
      .def_property_readonly("start", [](const Scenario& s) { return vector(s.file().start.q); }, "rad")
      .def_property_readonly("goal", [](const Scenario& s) { return vector(s.file().goal.q); }, "rad")
      .def_property_readonly("seed", [](const Scenario& s) { return s.file().params.seed; })
      .def("check", &Scenario::check, py::arg("q"), "Is the configuration (rad) free? Verdict and the pair hit")
      .def("plan", &Scenario::plan, py::arg("planner") = "pmd", py::arg("seed") = py::none(),
           py::arg("mode") = py::none(), py::arg("smoothing") = py::none(),
           "Plan from start to goal with any of planners(); seed, mode and smoothing override the planner block")
      .def("validate", &Scenario::validate, py::arg("path"), py::arg("resolution") = 0.0,
           "Re-check a path (waypoints x DOF, rad) densely, as handplan validate")
      .def("write_view", &Scenario::write_view, py::arg("file"), py::arg("plan") = py::none(),
           py::arg("three_dir") = py::none(), "Write handplan view's page of a Plan or a path (or of start and goal)")
      .def("__repr__", [](const Scenario& s) { return "<handplan.Scenario " + s.file().name + ">"; });

  m.def("load_robot", &load_robot, py::arg("path"), "A robot file, or a robot name from config/robots");
  m.def("load_scenario", &load_scenario, py::arg("path"), "A scenario file");
  m.def("make_scenario", &make_scenario, py::arg("robot"), py::arg("obstacles"), py::arg("start"), py::arg("goal"),
        py::arg("angles") = "deg", py::arg("name") = "python", py::arg("planner") = py::none(),
        "A scenario built in Python: obstacles as dicts in the scenario file's form, start and goal as "
        "{'arm': [...], 'hand': [...]} in `angles`");
}
