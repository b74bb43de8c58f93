// One joint of the SIL mock: a rigid inertia with viscous friction, driven by
// a cascaded servo as real drives run it (position loop -> velocity loop ->
// torque), integrated semi-implicitly in sub-steps of the control period.
//
//   position loop   v_ref = v_ff + shape(e),  e = setpoint - sensed position
//                   shape: Kp*e near zero, sqrt(2*a_c*(|e| - a_c/(2 Kp^2))) beyond,
//                   so corrections of large errors decelerate within a_c
//   velocity loop   a_des = Kv * (clamp(v_ref, +-v_max) - v)
//   torque          tau = clamp(J*a_des + b*v, +-tau_max)
//   plant           a = clamp((tau - b*v) / J, +-a_max);  v = clamp(v + a h, +-v_max);  q += v h
//
// Second order in closed loop: e'' + Kv e' + Kv Kp e = setpoint acceleration;
// Kv = 4 Kp makes it critically damped with natural frequency 2 Kp. Hard stops
// at the position range. Braking (mode Off, a fault, the e-stop, a disabled
// finger): decelerate at a_max to standstill, then hold.
#pragma once

#include "handplan/hal/joint.hpp"

namespace handplan::sim {

struct ServoParams {
  double inertia = 1e-3;           // kg m^2, reflected to the joint
  double friction = 0.0;           // N m s / rad, viscous
  double position_gain = 50.0;     // Kp, 1/s
  double velocity_gain = 200.0;    // Kv, 1/s
  double impedance_scale = 0.25;   // both gains times this in Impedance mode
  double correction_accel = 0.5;   // a_c as a fraction of the acceleration limit
  hal::JointLimits limits;         // the hardware: range (hard stops), velocity, acceleration, effort, current, temperature
  double torque_constant = 1.0;    // N m per A at the joint (gear included)
  double thermal_gain = 10.0;      // K per A^2 at steady state
  double thermal_time = 60.0;      // s
  double ambient = 25.0;           // deg C
  // Sensor noise (standard deviations) on the reported values.
  double position_noise = 0.0;     // rad
  double velocity_noise = 0.0;     // rad/s
  double effort_noise = 0.0;       // N m
};

// What the drive is told to do this sub-step.
enum class ServoDrive : unsigned char { Track, Brake };

struct ServoState {
  double position = 0.0;      // true joint position (rad)
  double velocity = 0.0;
  double acceleration = 0.0;  // over the last sub-step
  double effort = 0.0;        // torque the motor applied (N m)
  double temperature = 25.0;
  bool stuck = false;         // mechanically blocked: does not move whatever the torque
  bool hit_stop = false;      // ran into a hard stop in the last step
};

// One sub-step of length h. `setpoint` and `feed_forward` are the position
// and velocity references at this sub-step, `sensed` the position the drive
// measures (true position + any encoder error), `gain_scale` 1 (Position) or
// impedance_scale.
void servo_substep(const ServoParams& p, ServoDrive drive, double setpoint, double feed_forward, double sensed,
                   double gain_scale, double h, ServoState& s) noexcept;

// The first-order thermal model over one period dt at motor current i.
void servo_heat(const ServoParams& p, double current, double dt, ServoState& s) noexcept;

// The position loop's shaped velocity correction for error e.
double shaped_correction(double e, double kp, double accel) noexcept;

}  // namespace handplan::sim
