#include "handplan/planner/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The acceleration part of the unscaled profile at profile time tau in [0, ta].
PathState accel_part(const SegmentProfile& p, double tau) noexcept {
  PathState s;
  const double j = p.jerk;
  const double tj = p.tj;
  if (tj > 0.0 && tau < tj) {
    s.ddu = j * tau;
    s.du = 0.5 * j * tau * tau;
    s.u = j * tau * tau * tau / 6.0;
  } else if (tj > 0.0 && tau > p.ta - tj) {
    // Mirror image of the first jerk phase about the end of the part.
    const double r = p.ta - tau;
    s.ddu = j * r;
    s.du = p.peak_velocity - 0.5 * j * r * r;
    s.u = 0.5 * p.peak_velocity * p.ta - p.peak_velocity * r + j * r * r * r / 6.0;
  } else {
    const double v1 = 0.5 * j * tj * tj;
    const double u1 = j * tj * tj * tj / 6.0;
    const double r = tau - tj;
    s.ddu = p.peak_accel;
    s.du = v1 + p.peak_accel * r;
    s.u = u1 + v1 * r + 0.5 * p.peak_accel * r * r;
  }
  return s;
}

// The unscaled profile at profile time tau in [0, 2 ta + tv].
PathState base_profile(const SegmentProfile& p, double tau) noexcept {
  const double total = 2.0 * p.ta + p.tv;
  if (tau <= 0.0) return PathState{};
  if (tau >= total) return PathState{1.0, 0.0, 0.0};
  if (tau <= p.ta) return accel_part(p, tau);
  if (tau <= p.ta + p.tv) {
    PathState s;
    s.u = 0.5 * p.peak_velocity * p.ta + p.peak_velocity * (tau - p.ta);
    s.du = p.peak_velocity;
    s.ddu = 0.0;
    return s;
  }
  // Deceleration: the acceleration part run backwards from the end.
  const PathState m = accel_part(p, total - tau);
  return PathState{1.0 - m.u, m.du, -m.ddu};
}

// Index of the segment that holds time t: the last with start <= t.
int find_segment(const TrajectoryView& traj, double t, int hint) noexcept {
  const int segs = traj.waypoint_count - 1;
  if (segs <= 0) return 0;
  auto fits = [&](int i) {
    const bool after_start = traj.segments[i].start <= t;
    const bool before_next = i + 1 >= segs || traj.segments[i + 1].start > t;
    return after_start && before_next;
  };
  if (hint >= 0 && hint < segs) {
    if (fits(hint)) return hint;
    if (hint + 1 < segs && fits(hint + 1)) return hint + 1;
  }
  int lo = 0;
  int hi = segs - 1;
  while (lo < hi) {  // the last i with start <= t
    const int mid = lo + (hi - lo + 1) / 2;
    if (traj.segments[mid].start <= t) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

// Segment index and path state at time t (already clamped).
void locate(const TrajectoryView& traj, double t, int hint, int* segment, PathState* state) noexcept {
  if (traj.waypoint_count < 2) {
    *segment = 0;
    *state = PathState{};
    return;
  }
  const int i = find_segment(traj, t, hint);
  const SegmentProfile& p = traj.segments[i];
  *segment = i;
  // At (or past) the segment's end: exactly its end state. start + duration
  // and the next start can differ in the last bit; the next start rules.
  const double end = i + 2 < traj.waypoint_count ? traj.segments[i + 1].start : traj.duration;
  *state = evaluate_profile(p, t >= end ? p.duration : t - p.start);
}

void fill_sample(const TrajectoryView& traj, double t, int segment, const PathState& s,
                 TrajectorySample* out) noexcept {
  out->time = t;
  out->segment = segment;
  out->u = s.u;
  const DofVector& a = traj.waypoints[segment];
  if (traj.waypoint_count < 2) {
    out->position = a;
    out->velocity.setZero(a.size());
    out->acceleration.setZero(a.size());
    return;
  }
  const DofVector& b = traj.waypoints[segment + 1];
  out->position = (1.0 - s.u) * a + s.u * b;
  out->velocity = (b - a) * s.du;
  out->acceleration = (b - a) * s.ddu;
}

}  // namespace

Status validate_limits(const MotionLimits& limits) noexcept {
  if (limits.dof_count < 1 || limits.dof_count > kMaxDofs) return Status::InvalidArgument;
  for (int j = 0; j < limits.dof_count; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const double v = limits.velocity[k];
    const double a = limits.acceleration[k];
    const double jk = limits.jerk[k];
    if (!(std::isfinite(v) && v > 0.0) || !(std::isfinite(a) && a > 0.0) || !(jk > 0.0)) {
      return Status::InvalidArgument;
    }
  }
  return Status::Ok;
}

SegmentProfile plan_segment_profile(double v, double a, double j) noexcept {
  // Rest to rest over a distance of 1 (Biagiotti & Melchiorri, "Trajectory
  // Planning for Automatic Machines and Robots", sec. 3.4, with v0 = v1 = 0).
  SegmentProfile p;
  p.v_limit = v;
  p.a_limit = a;
  p.j_limit = j;
  const bool trapezoid = std::isinf(j);
  double tj = 0.0;
  double ta = 0.0;
  if (trapezoid) {
    ta = v / a;
  } else if (v * j >= a * a) {
    tj = a / j;
    ta = tj + v / a;
  } else {
    tj = std::sqrt(v / j);
    ta = 2.0 * tj;
  }
  double tv = 1.0 / v - ta;
  if (tv < 0.0) {  // the velocity limit is not reached
    tv = 0.0;
    if (trapezoid) {
      ta = std::sqrt(1.0 / a);
    } else if (a * a * a * 2.0 <= j * j) {  // 1 >= 2 a^3 / j^2: the acceleration limit is reached
      tj = a / j;
      ta = 0.5 * tj + std::sqrt(0.25 * tj * tj + 1.0 / a);
    } else {
      tj = std::cbrt(0.5 / j);
      ta = 2.0 * tj;
    }
  }
  p.tj = tj;
  p.ta = ta;
  p.tv = tv;
  p.jerk = trapezoid ? 0.0 : j;
  p.peak_accel = trapezoid ? a : j * tj;
  p.peak_velocity = p.peak_accel * (ta - tj);
  p.duration = 2.0 * ta + tv;
  p.time_scale = 1.0;
  return p;
}

PathState evaluate_profile(const SegmentProfile& p, double tau) noexcept {
  if (!(p.duration > 0.0)) return PathState{};
  const double t = std::clamp(tau, 0.0, p.duration);
  const double s = p.time_scale;
  const double total = 2.0 * p.ta + p.tv;
  const PathState b = base_profile(p, t >= p.duration ? total : std::min(t * s, total));
  PathState out;
  out.u = std::clamp(b.u, 0.0, 1.0);
  out.du = b.du * s;
  out.ddu = b.ddu * s * s;
  return out;
}

void segment_point(const TrajectoryView& traj, int segment, double u, DofVector* out) noexcept {
  const DofVector& a = traj.waypoints[segment];
  if (traj.waypoint_count < 2) {
    *out = a;
    return;
  }
  *out = (1.0 - u) * a + u * traj.waypoints[segment + 1];
}

Status evaluate(const TrajectoryView& traj, double t, TrajectorySample* out) noexcept {
  if (out == nullptr || traj.waypoint_count < 1 || traj.waypoints == nullptr || std::isnan(t)) {
    return Status::InvalidArgument;
  }
  const double tc = std::clamp(t, 0.0, traj.duration);
  int segment = 0;
  PathState s;
  locate(traj, tc, -1, &segment, &s);
  fill_sample(traj, tc, segment, s, out);
  return Status::Ok;
}

Status compute_trajectory(const DofVector* waypoints, int count, const MotionLimits& limits, double period,
                          DofVector* waypoint_store, SegmentProfile* segment_store, int capacity,
                          TrajectoryView* out) noexcept {
  if (out == nullptr) return Status::InvalidArgument;
  *out = TrajectoryView{};
  if (waypoints == nullptr || waypoint_store == nullptr || segment_store == nullptr || count < 1) {
    return Status::InvalidArgument;
  }
  if (count > capacity) return Status::CapacityExhausted;
  if (validate_limits(limits) != Status::Ok) return Status::InvalidArgument;
  if (!std::isfinite(period) || period < 0.0) return Status::InvalidArgument;
  const int n = limits.dof_count;
  for (int i = 0; i < count; ++i) {
    if (waypoints[i].size() != n || !waypoints[i].allFinite()) return Status::InvalidArgument;
  }
  for (int i = 0; i < count; ++i) waypoint_store[i] = waypoints[i];

  double t = 0.0;
  std::int64_t cycles = 0;
  for (int i = 0; i + 1 < count; ++i) {
    const DofVector& a = waypoint_store[i];
    const DofVector& b = waypoint_store[i + 1];
    double v = kInf;
    double acc = kInf;
    double jerk = kInf;
    for (int j = 0; j < n; ++j) {
      const double d = std::fabs(b[j] - a[j]);
      if (d > 0.0) {
        const auto k = static_cast<std::size_t>(j);
        v = std::min(v, limits.velocity[k] / d);
        acc = std::min(acc, limits.acceleration[k] / d);
        jerk = std::min(jerk, limits.jerk[k] / d);
      }
    }
    SegmentProfile p;
    if (std::isinf(v)) {
      p = SegmentProfile{};  // zero length: no motion, no time
    } else {
      p = plan_segment_profile(v, acc, jerk);
    }
    if (period > 0.0) {
      const double k = std::ceil(p.duration / period);
      const double stretched = k * period;
      p.start = static_cast<double>(cycles) * period;
      if (stretched > 0.0) {
        p.time_scale = std::min(1.0, p.duration / stretched);
        p.duration = stretched;
      }
      cycles += static_cast<std::int64_t>(k);
    } else {
      p.start = t;
      t += p.duration;
    }
    segment_store[i] = p;
  }
  out->waypoints = waypoint_store;
  out->segments = segment_store;
  out->waypoint_count = count;
  out->duration = period > 0.0 ? static_cast<double>(cycles) * period : t;
  out->period = period;
  return Status::Ok;
}

// ---- cursor ------------------------------------------------------------------------

Status TrajectoryCursor::start(const TrajectoryView& traj, double period) noexcept {
  if (traj.waypoint_count < 1 || traj.waypoints == nullptr || !std::isfinite(period) || !(period > 0.0)) {
    *this = TrajectoryCursor{};
    return Status::InvalidArgument;
  }
  *this = TrajectoryCursor{};
  traj_ = traj;
  period_ = period;
  return Status::Ok;
}

PathState TrajectoryCursor::Braking::at(double tau) const noexcept {
  const double j = jerk;
  const double u0 = from.u;
  const double v0 = from.du;
  const double a0 = from.ddu;
  PathState s;
  if (tau <= t1) {
    s.ddu = a0 - j * tau;
    s.du = v0 + a0 * tau - 0.5 * j * tau * tau;
    s.u = u0 + v0 * tau + 0.5 * a0 * tau * tau - j * tau * tau * tau / 6.0;
  } else {
    const double v1 = v0 + a0 * t1 - 0.5 * j * t1 * t1;
    const double u1 = u0 + v0 * t1 + 0.5 * a0 * t1 * t1 - j * t1 * t1 * t1 / 6.0;
    if (tau <= t1 + t2) {
      const double r = tau - t1;
      s.ddu = a1;
      s.du = v1 + a1 * r;
      s.u = u1 + v1 * r + 0.5 * a1 * r * r;
    } else {
      const double v2 = v1 + a1 * t2;
      const double u2 = u1 + v1 * t2 + 0.5 * a1 * t2 * t2;
      const bool done = tau >= t1 + t2 + t3;
      const double r = done ? t3 : tau - t1 - t2;
      s.ddu = done ? 0.0 : a1 + j * r;
      s.du = done ? 0.0 : v2 + a1 * r + 0.5 * j * r * r;
      s.u = u2 + v2 * r + 0.5 * a1 * r * r + j * r * r * r / 6.0;
    }
  }
  s.du = std::max(0.0, s.du);
  s.u = std::clamp(s.u, u0, 1.0);
  return s;
}

Status TrajectoryCursor::request_stop() noexcept {
  if (!started()) return Status::InvalidArgument;
  if (stopping_ || finished_) return Status::Ok;
  stopping_ = true;
  stop_ = Braking{};
  stop_.begin = have_last_ ? last_time_ : 0.0;
  stop_.segment = have_last_ ? last_segment_ : 0;
  stop_.from = have_last_ ? last_state_ : PathState{};
  if (traj_.waypoint_count < 2 || !(stop_.from.du > 0.0)) {
    // At rest (or about to be): hold here.
    stop_.from.du = 0.0;
    stop_.from.ddu = 0.0;
    return Status::Ok;
  }
  const SegmentProfile& p = traj_.segments[stop_.segment];
  const double a_max = p.a_limit;
  const double v0 = stop_.from.du;
  const double a0 = std::clamp(stop_.from.ddu, -a_max, a_max);
  stop_.from.ddu = a0;
  if (std::isinf(p.j_limit)) {
    // Trapezoid: full deceleration at once.
    stop_.a1 = -a_max;
    stop_.t2 = v0 / a_max;
    return Status::Ok;
  }
  const double j = p.j_limit;
  // Jerk down to -A, hold, jerk back up to 0 as the velocity reaches 0; or,
  // when that is too much, down to the a1 that meets v = 0 without a hold.
  double a1 = -a_max;
  double t2 = (v0 + a0 * a0 / (2.0 * j) - a_max * a_max / j) / a_max;
  if (t2 < 0.0) {
    t2 = 0.0;
    a1 = -std::sqrt(j * v0 + 0.5 * a0 * a0);
  }
  stop_.jerk = j;
  stop_.a1 = a1;
  stop_.t1 = std::max(0.0, (a0 - a1) / j);
  stop_.t2 = t2;
  stop_.t3 = -a1 / j;
  return Status::Ok;
}

Status TrajectoryCursor::next(TrajectorySample* out) noexcept {
  if (!started() || out == nullptr) return Status::InvalidArgument;
  const double t = static_cast<double>(cycle_) * period_;
  bool done = false;
  int segment = 0;
  PathState s;
  if (stopping_) {
    const double tau = t - stop_.begin;
    segment = stop_.segment;
    s = stop_.at(tau);
    done = tau >= stop_.duration();
  } else {
    const double tc = std::min(t, traj_.duration);
    locate(traj_, tc, segment_hint_, &segment, &s);
    segment_hint_ = segment;
    done = t >= traj_.duration;
  }
  fill_sample(traj_, t, segment, s, out);
  have_last_ = true;
  last_time_ = t;
  last_segment_ = segment;
  last_state_ = s;
  if (done) {
    finished_ = true;
    return Status::Ok;
  }
  ++cycle_;
  return Status::InProgress;
}

}  // namespace handplan
