#include "handplan/sim/servo.hpp"

#include <algorithm>
#include <cmath>

namespace handplan::sim {

double shaped_correction(double e, double kp, double accel) noexcept {
  if (kp <= 0.0) return 0.0;
  if (accel <= 0.0) return kp * e;
  // Linear within |e| <= a/kp^2, then the square root that a constant
  // deceleration a allows; both meet with equal value and slope there.
  const double knee = accel / (kp * kp);
  const double m = std::fabs(e);
  if (m <= knee) return kp * e;
  return std::copysign(std::sqrt(2.0 * accel * (m - 0.5 * knee)), e);
}

void servo_substep(const ServoParams& p, ServoDrive drive, double setpoint, double feed_forward, double sensed,
                   double gain_scale, double h, ServoState& s) noexcept {
  const hal::JointLimits& lim = p.limits;
  const double v = s.velocity;
  double a_des = 0.0;
  if (drive == ServoDrive::Track) {
    const double kp = p.position_gain * gain_scale;
    const double kv = p.velocity_gain * gain_scale;
    const double corr = shaped_correction(setpoint - sensed, kp, p.correction_accel * lim.acceleration);
    const double v_ref = std::clamp(feed_forward + corr, -lim.velocity, lim.velocity);
    a_des = kv * (v_ref - v);
  } else {
    a_des = -v / h;  // to standstill within this sub-step if the limits allow
  }
  const double tau = std::clamp(p.inertia * a_des + p.friction * v, -lim.effort, lim.effort);
  if (s.stuck) {
    // Blocked: the motor pushes against the block, nothing moves.
    s.effort = tau;
    s.velocity = 0.0;
    s.acceleration = 0.0;
    s.hit_stop = false;
    return;
  }
  const double a = std::clamp((tau - p.friction * v) / p.inertia, -lim.acceleration, lim.acceleration);
  double v_new = std::clamp(v + a * h, -lim.velocity, lim.velocity);
  // A brake does not reverse, and holds once it has stopped (exactly 0: no
  // creeping residue of the rounding).
  if (drive == ServoDrive::Brake && (v * v_new < 0.0 || std::fabs(v) <= lim.acceleration * h)) v_new = 0.0;
  double q_new = s.position + v_new * h;
  s.hit_stop = false;
  if (q_new < lim.lower) {
    q_new = lim.lower;
    v_new = 0.0;
    s.hit_stop = true;
  } else if (q_new > lim.upper) {
    q_new = lim.upper;
    v_new = 0.0;
    s.hit_stop = true;
  }
  s.acceleration = (v_new - v) / h;
  s.effort = s.hit_stop ? tau : p.inertia * s.acceleration + p.friction * v_new;
  s.velocity = v_new;
  s.position = q_new;
}

void servo_heat(const ServoParams& p, double current, double dt, ServoState& s) noexcept {
  if (p.thermal_time <= 0.0) return;
  const double target = p.ambient + p.thermal_gain * current * current;
  s.temperature += (target - s.temperature) * (dt / p.thermal_time);
}

}  // namespace handplan::sim
