// Every compile-time capacity of the core, in one place. Buffers sized from
// these never grow; a full buffer returns a status (Status::CapacityExhausted
// or a more specific one), never writes past its end.
//
// Two profiles: the host's (the default: every robot in config/, the full-space
// baselines, 64 obstacles) and the microcontroller's (HANDPLAN_MCU_PROFILE, the
// CMake option of the same name, on by default with cmake/toolchains/
// cortex-m7.cmake): sized for the robot the firmware image carries (sah_arm3),
// one scene of up to 16 obstacles and the scalar checker, so that the image's
// RAM fits a 512 KiB part (docs/FIRMWARE.md, "The MCU profile").
#pragma once

#if defined(HANDPLAN_MCU_PROFILE) && HANDPLAN_MCU_PROFILE
#define HANDPLAN_CAPACITY(host, mcu) (mcu)
#else
#define HANDPLAN_CAPACITY(host, mcu) (host)
#endif

namespace handplan {

// true in the microcontroller profile.
inline constexpr bool kMcuProfile = HANDPLAN_CAPACITY(false, true);

// ---- robot --------------------------------------------------------------------
inline constexpr int kMaxArmJoints = HANDPLAN_CAPACITY(7, 3);  // 3 for sah_arm3, 6 for the TX90, 7 for the Panda
inline constexpr int kHandDofs = 13;        // SAH: 4 fingers x 3 + thumb rotation
inline constexpr int kHandJoints = 17;      // + the 4 distal joints coupled 1:1
inline constexpr int kMaxFrames = HANDPLAN_CAPACITY(32, 24);  // kinematic frames (fixed ones included; sah_arm3: 21)
inline constexpr int kMaxDofs = kMaxArmJoints + kHandDofs;
inline constexpr int kMaxPmdDims = kHandDofs;  // 11 for the glove model, 13 for the SUN one
inline constexpr int kMaxRobotShapes = HANDPLAN_CAPACITY(48, 28);  // collision shapes on the robot (sah_arm3: 25)
inline constexpr int kMaxHullVertices = HANDPLAN_CAPACITY(48, 40);  // vertices of one convex hull (sah_arm3: 37)
inline constexpr int kMaxAllowedPairs = 96;    // link pairs exempt from self-collision
inline constexpr int kMaxSelfPairs = 256;      // shape pairs checked for self-collision
inline constexpr int kNameLength = 32;         // names, NUL included

// ---- scene --------------------------------------------------------------------
inline constexpr int kMaxObstacles = HANDPLAN_CAPACITY(64, 16);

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
inline constexpr int kRoadmapNodes = HANDPLAN_CAPACITY(4096, 1024);  // roadmap nodes (run-time cap: planner.max_nodes)
// pmd-connect's two trees together (planner/pmd_connect.hpp; run-time cap:
// planner.max_nodes): 181 B per node, 1.48 MB, less than FIND PATH's roadmap.
// Why twice the full-space baselines' nodes: docs/PLANNER.md, "pmd-connect".
inline constexpr int kConnectNodes = HANDPLAN_CAPACITY(8192, 1024);
inline constexpr int kRoadmapEdges = HANDPLAN_CAPACITY(32768, 4096);  // roadmap edges (8 per node on the host, 4 on an MCU)
inline constexpr int kPathCapacity = HANDPLAN_CAPACITY(512, 64);  // waypoints (or node ids) of one path
inline constexpr int kNearestCapacity = 32;   // neighbours one k-nearest query returns
// FIND PATH: arm configurations θ_k along the line (k_max; the paper's
// scenarios: 21) and hand configurations in S (N = n_per_dim * j; at most
// 8 * 11 = 88 with the defaults), each a DofVector.
inline constexpr int kMaxLayers = HANDPLAN_CAPACITY(256, 64);
inline constexpr int kMaxHandSet = HANDPLAN_CAPACITY(256, 128);

// ---- batched checks -------------------------------------------------------------
// Configurations one batched check evaluates together (a multiple of every
// SIMD width: 4 with AVX, 2 with SSE2 / NEON, 1 scalar). A raked edge check
// takes this many of its points per round (docs/COLLISION.md, "Batched checks").
inline constexpr int kBatchLanes = HANDPLAN_CAPACITY(8, 2);

// ---- firmware API (firmware_api/src/firmware.cpp) ------------------------------
// The static context's planner: FIND PATH's roadmap and PMD-Connect's trees
// share one slot (the larger of the two), and the solved path and its
// trajectory hold kFirmwarePathWaypoints each. On an MCU the roadmap holds
// 1,024 nodes with 4 edges each on average and PMD-Connect's trees as many
// nodes (docs/FIRMWARE.md, "The MCU profile").
inline constexpr int kFirmwareRoadmapNodes = HANDPLAN_CAPACITY(4096, 1024);
inline constexpr int kFirmwareRoadmapEdges = HANDPLAN_CAPACITY(32768, 4096);
// Twice FIND PATH's roadmap nodes fit in its memory on the host (181 B per
// tree node against 201 B per roadmap node plus 8 edges of 32 B).
inline constexpr int kFirmwareConnectNodes = HANDPLAN_CAPACITY(8192, 1024);
inline constexpr int kFirmwarePathWaypoints = HANDPLAN_CAPACITY(512, 64);

}  // namespace handplan

#undef HANDPLAN_CAPACITY
