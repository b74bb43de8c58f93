// Seeded random clutter around a scenario's grasp target (docs/SCENARIOS.md):
// bars (cylinders) and boxes of varied sizes and orientations, drawn one at a
// time from a caller-seeded generator. An item is re-drawn until the start and
// the goal stay valid with it and (by default) the arm and palm sweep along the
// direct motion stays clear of it; the FIRST item is also re-drawn until it alone
// makes the direct start -> goal motion collide (at the scenario's edge
// resolution), so every clutter scene blocks the direct motion whatever else
// it holds. Items are accepted on their own merits, never against each other,
// so the first N items of a draw with count M > N are the draw with count N:
// the scaling study grows one scene by adding obstacles.
// Host only (nlohmann-json, exceptions).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan::scenes {

struct ClutterOptions {
  std::uint64_t seed = 1;
  int count = 8;                    // items to add
  double region_radius = 0.20;      // m: centres of items 2.. lie within this of the target point
  bool keep_all = true;             // keep every obstacle of the base scenario ...
  std::vector<std::string> keep;    // ... or only these (by name; "obstacle[i]" for unnamed ones)
  // Keep the rigid part's direct sweep clear (SceneProbe::rigid_direct): items
  // may block the fingers' way, not the arm's or the palm's, the problem class
  // of the paper (FIND PATH keeps the arm on the straight line). Off: items
  // anywhere (then FIND PATH often cannot pass, by construction).
  bool clear_rigid_sweep = true;
  long max_draws = 200000;          // give up (LoadError) after this many draws in all
  std::string name;                 // the output scenario's name; empty: clutter-<count>-seed<seed>
  std::string command;              // the command line, recorded in the description
};

struct ClutterResult {
  nlohmann::ordered_json scenario;  // the base scenario with the clutter added (handplan-scenario/1)
  long draws = 0;                   // items drawn, accepted or not
  Vec3 target = Vec3::Zero();       // the grasp target point (m, world)
  std::string first_item_contact;   // what the direct motion hits with the first item alone
};

// An obstacle and its scenario JSON (name, type, xyz, rpy, sizes; lengths
// rounded to 0.1 mm, angles to 0.01 deg, or 1e-4 rad when to_rad is 1), the
// obstacle built from exactly the rounded numbers.
struct ObstacleSpec {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  Obstacle obstacle;
};
// A cylinder along R's z axis (`length` its full length), a box of full `size`.
ObstacleSpec cylinder_obstacle(const std::string& name, const Vec3& centre, const Mat3& R, double radius, double length,
                               double to_rad);
ObstacleSpec box_obstacle(const std::string& name, const Vec3& centre, const Mat3& R, const Vec3& size, double to_rad);

// A uniform random rotation (Shoemake's subgroup algorithm), a point uniform
// in the ball of `radius` around the origin; both drawn from `rng`.
Mat3 random_rotation(Rng& rng);
Vec3 in_ball(Rng& rng, double radius);

// The grasp target of a scenario: the mean of the palm centre and the four
// fingertips at the goal configuration (world frame, m).
Vec3 grasp_target(const std::string& scenario_path);

// Draws the clutter for the scenario file `base_path`. Throws io::LoadError
// when the base does not load or max_draws is exceeded.
ClutterResult make_clutter(const std::string& base_path, const ClutterOptions& options);

}  // namespace handplan::scenes
