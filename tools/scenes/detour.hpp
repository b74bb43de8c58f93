// Seeded scenes in which the arm must leave the straight start-goal line
// (docs/SCENARIOS.md, "Detour scenes"): the base scenario's task with the
// arm's start and goal jittered, a blocker box around a point of an arm link
// at one of FIND PATH's inner layers, and bars across the hand's way.
//
// A draw is accepted only when
//   - start and goal are valid;
//   - the tube certificate holds: FIND PATH's arm-tube proof (pmd_planner.hpp,
//     prove_tube_layer) shows that at some inner layer k every arm
//     configuration within ρ of θ_k collides through the robot's rigid shapes
//     whatever the hand does, so no j can help the paper's planner;
//   - the direct motion collides (it crosses the blocker);
//   - the full-space RRT-Connect (the reference) solves the scene with each of
//     seeds 1..reference_runs within reference_checks checks, and each path
//     passes the dense independent validation (validate_path).
// Host only (nlohmann-json, exceptions).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace handplan::scenes {

struct DetourOptions {
  std::uint64_t seed = 1;
  int bars = 2;                       // bars across the hand's way
  double arm_jitter = 0.12;           // start and goal arm joints within this (normalized) of the base's
  double blocker_min = 0.07;          // m: the blocker box's sides, uniform in [min, max]
  double blocker_max = 0.14;
  // The blocker's sides at least this times how far its point moves over the
  // tube's box at the layer (0: blocker_min alone; a long arm such as the
  // TX90's, whose points move far over a small box, wants 1).
  double spread_cover = 0.0;
  std::vector<std::string> keep{"floor"};  // base obstacles kept, by name
  int reference_runs = 3;
  std::int64_t reference_checks = 150000;
  long max_draws = 4000;              // give up (LoadError) after this many draws in all
  std::string name;                   // empty: detour-seed<seed>
  std::string command;                // the command line, recorded in the description
};

struct DetourResult {
  nlohmann::ordered_json scenario;    // handplan-scenario/1
  long draws = 0;                     // candidate blockers drawn
  int blocked_layer = -1;             // the certified layer k and FIND PATH's k_max
  int k_max = 0;
  std::string blocker;                // the rigid shape and the obstacle of the certificate
  std::vector<std::int64_t> reference_checks;  // the reference planner's checks per seed
};

// Draws a detour scene from the scenario file `base_path`. Throws io::LoadError
// when the base does not load or max_draws is exceeded.
DetourResult make_detour(const std::string& base_path, const DetourOptions& options);

}  // namespace handplan::scenes
