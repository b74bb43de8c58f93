// Time parameterization of a waypoint path for execution: stop-and-go along
// each straight segment with a jerk-limited (double-S) profile on the
// segment's path parameter u in [0, 1].
//
//   q(t) = (1 - u(t)) * w_i + u(t) * w_{i+1}   on segment i
//
// Every joint moves along the validated straight segment, synchronized (one
// parameter for all of them), never leaving it; the velocity is continuous
// (zero at every waypoint) and so is the acceleration (jerk-limited). The
// per-segment limits on u are the tightest of the joints':
//   V = min_j v_j / |d_j|,  A = min_j a_j / |d_j|,  J = min_j j_j / |d_j|,  d = w_{i+1} - w_i,
// so |q_j'| <= v_j, |q_j''| <= a_j, |q_j'''| <= j_j for every joint at every
// instant. With a control period, every segment's duration is stretched to a
// whole number of periods (time scaled by T/T' <= 1: every derivative only
// shrinks), so each waypoint is a sample, exactly, at rest.
//
// Jerk = +infinity gives trapezoidal velocity profiles (acceleration jumps).
// Nothing here allocates; the trajectory copies its waypoints.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/path.hpp"

namespace handplan {

// Per-DOF limits (configuration order: arm joints, then the 13 hand DOF).
struct MotionLimits {
  int dof_count = 0;
  std::array<double, kMaxDofs> velocity{};      // rad/s
  std::array<double, kMaxDofs> acceleration{};  // rad/s^2
  std::array<double, kMaxDofs> jerk{};          // rad/s^3 (+inf: not limited)
};

// Ok, or InvalidArgument: dof_count outside 1..kMaxDofs, a velocity or
// acceleration not finite and positive, a jerk not positive (NaN included).
Status validate_limits(const MotionLimits& limits) noexcept;

// The time law of one segment: u from 0 to 1, at rest at both ends.
struct SegmentProfile {
  double start = 0.0;       // s, trajectory time at which the segment starts
  double duration = 0.0;    // s (0 for a segment of zero length)
  // The unscaled double-S: phases of the acceleration part (the deceleration
  // part mirrors it), peak values, in units of u.
  double tj = 0.0;          // s, each jerk phase
  double ta = 0.0;          // s, the whole acceleration part
  double tv = 0.0;          // s, constant velocity
  double jerk = 0.0;        // 1/s^3 (0 for a trapezoid)
  double peak_accel = 0.0;  // 1/s^2
  double peak_velocity = 0.0;  // 1/s
  double time_scale = 1.0;  // <= 1: profile time = time_scale * segment time
  // The limits on u this segment allows (for stops): V, A, J above.
  double v_limit = 0.0;
  double a_limit = 0.0;
  double j_limit = 0.0;     // +inf for a trapezoid
};

// u and its time derivatives.
struct PathState {
  double u = 0.0;
  double du = 0.0;
  double ddu = 0.0;
};

// The fastest rest-to-rest profile over u in [0, 1] under |u'| <= v,
// |u''| <= a, |u'''| <= j (j = +inf: trapezoid). v, a > 0 finite, j > 0.
SegmentProfile plan_segment_profile(double v, double a, double j) noexcept;
// The profile's state `tau` seconds into the segment (clamped to [0, duration]).
PathState evaluate_profile(const SegmentProfile& p, double tau) noexcept;

struct TrajectorySample {
  double time = 0.0;        // s
  int segment = 0;          // segment i runs from waypoint i to i + 1
  double u = 0.0;           // path parameter on it
  DofVector position;       // rad
  DofVector velocity;       // rad/s
  DofVector acceleration;   // rad/s^2
};

// A read-only view of a computed trajectory (what the cursor and evaluate
// work on; Trajectory<N>::view() makes one).
struct TrajectoryView {
  const DofVector* waypoints = nullptr;
  const SegmentProfile* segments = nullptr;  // waypoint_count - 1 of them
  int waypoint_count = 0;
  double duration = 0.0;
  double period = 0.0;                       // the control period it was quantized to (0: none)
};

// The state at time t (clamped to [0, duration]). InvalidArgument for an
// empty view or a NaN time.
Status evaluate(const TrajectoryView& traj, double t, TrajectorySample* out) noexcept;
// Position at path parameter u on segment i: (1 - u) w_i + u w_{i+1}.
void segment_point(const TrajectoryView& traj, int segment, double u, DofVector* out) noexcept;

// The time parameterization of `count` waypoints into caller-provided
// storage (Trajectory<N> wraps it). period > 0 quantizes segment durations to
// whole periods; 0 leaves them continuous.
Status compute_trajectory(const DofVector* waypoints, int count, const MotionLimits& limits, double period,
                          DofVector* waypoint_store, SegmentProfile* segment_store, int capacity,
                          TrajectoryView* out) noexcept;

template <std::size_t N>
class Trajectory {
 public:
  static_assert(N >= 1, "a trajectory holds at least one waypoint");
  static constexpr std::size_t capacity() noexcept { return N; }

  // Ok; InvalidArgument (no waypoints, a waypoint of another size than
  // limits.dof_count, a NaN or infinite value, bad limits, a negative or NaN
  // period); CapacityExhausted (more than N waypoints). On error the
  // trajectory is empty.
  Status compute(const DofVector* waypoints, std::size_t count, const MotionLimits& limits,
                 double period = 0.0) noexcept {
    if (count > N) {
      clear();
      return Status::CapacityExhausted;
    }
    const Status st = compute_trajectory(waypoints, static_cast<int>(count), limits, period, waypoints_.data(),
                                         segments_.data(), static_cast<int>(N), &view_);
    if (st != Status::Ok) clear();
    return st;
  }
  template <std::size_t M>
  Status compute(const WaypointPath<M>& path, const MotionLimits& limits, double period = 0.0) noexcept {
    return compute(path.data(), path.size(), limits, period);
  }
  void clear() noexcept { view_ = TrajectoryView{}; }

  bool empty() const noexcept { return view_.waypoint_count == 0; }
  const TrajectoryView& view() const noexcept { return view_; }
  double duration() const noexcept { return view_.duration; }
  int waypoint_count() const noexcept { return view_.waypoint_count; }
  int segment_count() const noexcept { return view_.waypoint_count > 0 ? view_.waypoint_count - 1 : 0; }
  const DofVector& waypoint(int i) const noexcept { return waypoints_[static_cast<std::size_t>(i)]; }
  const SegmentProfile& segment(int i) const noexcept { return segments_[static_cast<std::size_t>(i)]; }
  // When the trajectory is at waypoint i (at rest): the start of segment i,
  // or the end for the last waypoint.
  double waypoint_time(int i) const noexcept {
    return i < segment_count() ? segments_[static_cast<std::size_t>(i)].start : view_.duration;
  }
  Status evaluate(double t, TrajectorySample* out) const noexcept { return handplan::evaluate(view_, t, out); }

 private:
  std::array<DofVector, N> waypoints_{};
  std::array<SegmentProfile, N> segments_{};
  TrajectoryView view_;
};

using DefaultTrajectory = Trajectory<static_cast<std::size_t>(kPathCapacity)>;

// Steps through a trajectory one control period at a time (sample k at
// t = k * period), and can stop it under control: a jerk-limited braking
// profile along the current segment, within that segment's limits, that
// ends at rest on the segment (it never overshoots the segment's end,
// because the planned profile itself is one way to stop there).
class TrajectoryCursor {
 public:
  // Binds a trajectory (its storage must outlive the cursor) and rewinds to
  // t = 0. InvalidArgument for an empty trajectory or a period that is not
  // finite and positive.
  Status start(const TrajectoryView& traj, double period) noexcept;

  // The sample at the current cycle, then advances one period. InProgress
  // while motion remains after this sample; Ok when this sample is the final
  // one (the goal, or the stop point, at rest) and for every call after it.
  // InvalidArgument before start() or for a null out.
  Status next(TrajectorySample* out) noexcept;

  // Controlled stop from the last sample returned (from the start if none
  // was). Ok; idempotent once stopping.
  Status request_stop() noexcept;

  bool started() const noexcept { return traj_.waypoint_count > 0; }
  bool stopping() const noexcept { return stopping_; }
  bool finished() const noexcept { return finished_; }
  std::int64_t cycle() const noexcept { return cycle_; }
  double time() const noexcept { return static_cast<double>(cycle_) * period_; }
  // Duration of the braking profile in use (0 when not stopping).
  double stop_duration() const noexcept { return stopping_ ? stop_.duration() : 0.0; }
  const TrajectoryView& trajectory() const noexcept { return traj_; }

 private:
  // A braking profile, from the state `from` at time `begin` on segment
  // `segment`: jerk -jerk for t1, constant acceleration a1 for t2, jerk +jerk
  // for t3 (0 for each while at rest).
  struct Braking {
    double begin = 0.0;
    int segment = 0;
    PathState from;
    double jerk = 0.0, a1 = 0.0;
    double t1 = 0.0, t2 = 0.0, t3 = 0.0;

    double duration() const noexcept { return t1 + t2 + t3; }
    // The state tau after `begin` (at rest at the end once tau >= duration()).
    PathState at(double tau) const noexcept;
  };

  TrajectoryView traj_;
  double period_ = 0.0;
  std::int64_t cycle_ = 0;
  bool finished_ = false;
  // The last sample handed out (where a stop begins).
  bool have_last_ = false;
  double last_time_ = 0.0;
  int last_segment_ = 0;
  PathState last_state_;
  bool stopping_ = false;
  Braking stop_;  // while stopping_
  int segment_hint_ = 0;
};

}  // namespace handplan
