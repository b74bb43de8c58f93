// Every compile-time capacity of the core, in one place. Buffers sized from
// these never grow; a full buffer returns a status (Status::CapacityExhausted
// or a more specific one), never writes past its end.
#pragma once

namespace handplan {

// ---- robot --------------------------------------------------------------------
inline constexpr int kMaxArmJoints = 7;     // 3 for sah_arm3, 6 for the TX90
inline constexpr int kHandDofs = 13;        // SAH: 4 fingers x 3 + thumb rotation
inline constexpr int kHandJoints = 17;      // + the 4 distal joints coupled 1:1
inline constexpr int kMaxFrames = 32;       // kinematic frames (fixed ones included)
inline constexpr int kMaxDofs = kMaxArmJoints + kHandDofs;
inline constexpr int kMaxPmdDims = kHandDofs;  // 11 for the glove model, 13 for the SUN one
inline constexpr int kMaxRobotShapes = 48;     // collision shapes on the robot
inline constexpr int kMaxHullVertices = 48;    // vertices of one convex hull
inline constexpr int kMaxAllowedPairs = 96;    // link pairs exempt from self-collision
inline constexpr int kMaxSelfPairs = 256;      // shape pairs checked for self-collision
inline constexpr int kNameLength = 32;         // names, NUL included

// ---- scene --------------------------------------------------------------------
inline constexpr int kMaxObstacles = 64;

}  // namespace handplan
