// Not the paper's: before any sample, a proof that the query cannot succeed.
// Every roadmap edge joins layers k-1, k, k+1, so every path has a node in
// every layer, and a node of layer k has its arm within ρ of θ_k (on the
// line, or a trial's draw from that ball, inside [0,1]^n). If every arm
// configuration of the box [θ_k - ρ, θ_k + ρ] ∩ [0,1]^n (which holds the
// ball) collides through the robot's rigid shapes, for any hand, no node can
// exist there at any j: the arm must leave the line (docs/PLANNER.md, "The
// arm-tube proof"). No check and no random draw, so plans are unchanged.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "handplan/config/capacities.hpp"
#include "handplan/geometry/arm_box_proof.hpp"
#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/cursor.hpp"

namespace handplan {

// Interval evaluations the arm-tube proof may spend per layer (arm_box_proof.hpp).
inline constexpr int kTubeProofBoxes = 256;

// The arm-tube proof of one layer: does every arm configuration of the box
// [centre - rho, centre + rho] ∩ [0,1]^n (normalized; the box holds FIND
// PATH's ball of radius rho) collide through the robot's rigid shapes, for
// any hand? Widened by a hair: the ball's draws and the normalized -> rad map
// round.
inline ArmBoxProof prove_tube_layer(const RobotModel& robot, const Scene& scene, const DofVector& centre, double rho,
                                    int max_boxes = kTubeProofBoxes) noexcept {
  constexpr double kSlack = 1e-9;
  std::array<double, kMaxArmJoints> lo{}, hi{};
  for (int i = 0; i < robot.arm_dofs; ++i) {
    const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
    lo[static_cast<std::size_t>(i)] = denormalize(d, std::fmax(0.0, centre[i] - rho - kSlack)) - kSlack;
    hi[static_cast<std::size_t>(i)] = denormalize(d, std::fmin(1.0, centre[i] + rho + kSlack)) + kSlack;
  }
  return prove_arm_box_collides(robot, scene, lo.data(), hi.data(), max_boxes);
}

namespace find_path {

// The proof over the inner layers 1 .. k_max-2, one layer per unit.
class TubeProof : public UnitCursor<TubeProof> {
 public:
  void begin() noexcept { k_ = 1; }

 private:
  friend UnitCursor<TubeProof>;

  // One layer. InProgress: more layers to prove; Ok: none is blocked;
  // ArmTubeBlocked: layer result.blocked_layer is, by result.blocked_contact.
  template <class Map>
  Status unit(Context<Map>& ctx) noexcept {
    if (k_ >= ctx.k_max - 1) return Status::Ok;
    const int k = k_++;
    const ArmBoxProof proof = prove_tube_layer(ctx.checker.space().robot(), ctx.checker.world().scene(),
                                               ctx.theta[static_cast<std::size_t>(k)], ctx.params.rho);
    if (!proof.proven) return Status::InProgress;
    ctx.result.blocked_layer = k;
    ctx.result.blocked_contact = Contact{ContactKind::Scene, proof.shape, proof.obstacle};
    return Status::ArmTubeBlocked;
  }

  int k_ = 1;  // the next inner layer to prove blocked
};

}  // namespace find_path
}  // namespace handplan
