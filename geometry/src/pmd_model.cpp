#include "handplan/geometry/pmd_model.hpp"

#include <cmath>

namespace handplan {

void hand_from_glove(const PmdModel& pmd, const PmdVector& glove, HandVector& hand_norm) noexcept {
  for (int d = 0; d < kHandDofs; ++d) {
    const auto i = static_cast<std::size_t>(d);
    const int c = pmd.coordinate[i];
    hand_norm[d] = pmd.offset[i] + (c >= 0 ? pmd.gain[i] * glove[c] : 0.0);
  }
}

Status glove_from_hand(const PmdModel& pmd, const HandVector& hand_norm, PmdVector& glove,
                       int* broken_dof) noexcept {
  glove.setConstant(pmd.dims, NAN);
  // First pass: each coordinate takes the value of the first DOF it drives.
  for (int d = 0; d < kHandDofs; ++d) {
    const auto i = static_cast<std::size_t>(d);
    const int c = pmd.coordinate[i];
    if (c >= 0 && std::isnan(glove[c])) glove[c] = (hand_norm[d] - pmd.offset[i]) / pmd.gain[i];
  }
  for (int c = 0; c < pmd.dims; ++c) {
    if (std::isnan(glove[c])) {  // a coordinate that drives no DOF: a broken model
      if (broken_dof != nullptr) *broken_dof = -1;
      return Status::InvalidArgument;
    }
  }
  // Second pass: every DOF must be reproduced by the map.
  HandVector back;
  hand_from_glove(pmd, glove, back);
  for (int d = 0; d < kHandDofs; ++d) {
    if (!(std::fabs(back[d] - hand_norm[d]) <= kPmdMapTolerance)) {
      if (broken_dof != nullptr) *broken_dof = d;
      return Status::NotInPmdMap;
    }
  }
  if (broken_dof != nullptr) *broken_dof = -1;
  return Status::Ok;
}

}  // namespace handplan
