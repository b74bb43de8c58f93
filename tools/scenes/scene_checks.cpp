#include "scene_checks.hpp"

#include "contact_text.hpp"
#include "handplan/planner/local_planner.hpp"

namespace handplan::scenes {

SceneProbe::SceneProbe(const io::ScenarioFile& s)
    : s_(s), checker_(std::make_unique<ConfigChecker>()), resolution_(s.params.edge_resolution) {
  if (checker_->init(s.robot.get(), s.scene.get()) != Status::Ok) {
    throw io::LoadError(s.path + ": the collision world rejected the robot or the scene");
  }
  // The rigid part: every shape whose frame comes before the first frame a
  // hand DOF drives (frames are stored parents first).
  rigid_robot_ = std::make_unique<RobotModel>(*s.robot);
  int first_hand = s.robot->frame_count;
  for (int i = s.robot->frame_count - 1; i >= 0; --i) {
    if (s.robot->frames[static_cast<std::size_t>(i)].dof >= s.robot->arm_dofs) first_hand = i;
  }
  rigid_robot_->shape_count = 0;
  for (int i = 0; i < s.robot->shape_count; ++i) {
    const RobotShape& shape = s.robot->shapes[static_cast<std::size_t>(i)];
    if (shape.frame < first_hand) rigid_robot_->shapes[static_cast<std::size_t>(rigid_robot_->shape_count++)] = shape;
  }
  rigid_checker_ = std::make_unique<ConfigChecker>();
  if (rigid_checker_->init(rigid_robot_.get(), s.scene.get()) != Status::Ok) {
    throw io::LoadError(s.path + ": the collision world rejected the robot's rigid part");
  }
  start_status_ = checker_->space().from_joints(s.start.q, xs_);
  goal_status_ = checker_->space().from_joints(s.goal.q, xg_);
}

SceneProbe::~SceneProbe() = default;

void SceneProbe::bind(const Scene* scene) { checker_->set_scene(scene != nullptr ? scene : s_.scene.get()); }

EndpointVerdict SceneProbe::endpoint(const io::GivenConfig& c, const DofVector& x, Status st, const char* which,
                                     const Scene* scene) {
  EndpointVerdict v;
  v.problem = io::range_violation(s_, c, which);
  if (v.problem.empty()) v.problem = io::pmd_map_violation(s_, c, which);
  if (v.problem.empty() && st != Status::Ok) v.problem = std::string(which) + ": " + status_name(st);
  if (!v.problem.empty()) return v;
  bind(scene);
  Rejection why = Rejection::None;
  Contact contact;
  if (!checker_->valid(x, &why, &contact)) {
    v.problem = std::string(which) + ": " + rejection_name(why) + ": " + contact_text(checker_->world(), contact);
    return v;
  }
  v.valid = true;
  return v;
}

EndpointVerdict SceneProbe::start(const Scene* scene) { return endpoint(s_.start, xs_, start_status_, "start", scene); }
EndpointVerdict SceneProbe::goal(const Scene* scene) { return endpoint(s_.goal, xg_, goal_status_, "goal", scene); }

DirectVerdict SceneProbe::direct(const Scene* scene) { return direct_with(*checker_, scene); }
DirectVerdict SceneProbe::rigid_direct(const Scene* scene) { return direct_with(*rigid_checker_, scene); }

DirectVerdict SceneProbe::direct_with(ConfigChecker& checker, const Scene* scene) {
  DirectVerdict v;
  if (start_status_ != Status::Ok || goal_status_ != Status::Ok) {
    v.collides = true;
    v.contact = "start or goal outside the planning space";
    return v;
  }
  checker.set_scene(scene != nullptr ? scene : s_.scene.get());
  // The local planner's own sampling; remember the first invalid sample.
  struct Validity {
    ConfigChecker* checker;
    Contact* contact;
    DofVector* bad;
    bool operator()(const DofVector& x) const {
      if (checker->valid(x, nullptr, contact)) return true;
      *bad = x;
      return false;
    }
  };
  Contact contact;
  DofVector bad;
  LocalPlanner<Validity> lp(Validity{&checker, &contact, &bad}, resolution_);
  if (bisection_depth((xg_ - xs_).norm(), resolution_) < 0) {
    throw io::LoadError(s_.path + ": the direct motion is too long for the local planner at this resolution");
  }
  const bool free = lp.check_segment(xs_, xg_, true);
  v.checks = static_cast<long>(lp.checks());
  if (!free) {
    v.collides = true;
    v.contact = contact_text(checker.world(), contact);
    const DofVector d = xg_ - xs_;
    v.t = d.squaredNorm() > 0.0 ? (bad - xs_).dot(d) / d.squaredNorm() : 0.0;
  }
  return v;
}

}  // namespace handplan::scenes
