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

// ---- planner --------------------------------------------------------------------
// Memory (x86-64; a DofVector is kMaxDofs doubles + its size, padded to 176 B):
//   Roadmap<kRoadmapNodes, kRoadmapEdges>: 201 B per node (configuration,
//   layer, tag, adjacency head, union-find parent and rank) + 32 B per edge
//   = 1,871,904 B (1.8 MiB) at the defaults (checked in
//   tests/planner/test_roadmap.cpp, written down in docs/ROADMAP.md).
//   GraphSearch over it: 36 B per node (cost, parents, heap) = ~147 KB.
//   A waypoint path: 176 B per waypoint = ~90 KB at kPathCapacity.
// The paper's roadmaps had ~200 nodes; the defaults leave room for all H
// dimensions of FIND PATH accumulated in one roadmap (sum of N = 8j samples
// over j = 1..11 per arm layer) and for the full-space baselines. Smaller
// targets instantiate the templates with smaller capacities.
inline constexpr int kRoadmapNodes = 4096;    // roadmap nodes (run-time cap: planner.max_nodes)
// pmd-connect's two trees together (planner/pmd_connect.hpp; run-time cap:
// planner.max_nodes): 181 B per node, 1.48 MB, less than FIND PATH's roadmap.
// Why twice the full-space baselines' nodes: docs/PLANNER.md, "pmd-connect".
inline constexpr int kConnectNodes = 8192;
inline constexpr int kRoadmapEdges = 32768;   // roadmap edges (8 per node on average)
inline constexpr int kPathCapacity = 512;     // waypoints (or node ids) of one path
inline constexpr int kNearestCapacity = 32;   // neighbours one k-nearest query returns
inline constexpr int kMaxLayers = 256;        // FIND PATH: arm configurations θ_k along the line (k_max)
inline constexpr int kMaxHandSet = 256;       // FIND PATH: hand configurations in S (N = n_per_dim * j)

// ---- batched checks -------------------------------------------------------------
// Configurations one batched check evaluates together (a multiple of every
// SIMD width: 4 with AVX, 2 with SSE2 / NEON, 1 scalar). A raked edge check
// takes this many of its points per round (docs/COLLISION.md, "Batched checks").
inline constexpr int kBatchLanes = 8;

}  // namespace handplan
