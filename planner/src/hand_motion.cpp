#include "handplan/planner/hand_motion.hpp"

#include <cmath>
#include <limits>

namespace handplan {

namespace {

bool finite_vector(const PmdVector& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

bool valid_model(const PmdModel& m) noexcept {
  const int h = m.dims;
  if (h < 1 || h > kMaxPmdDims || m.published < 0 || m.published > h) return false;
  if (m.basis.rows() != h || m.basis.cols() != h || m.mean.size() != h || m.half_side.size() != h) return false;
  for (int i = 0; i < h; ++i) {
    if (!(m.half_side[i] > 0.0) || !std::isfinite(m.half_side[i]) || !std::isfinite(m.mean[i])) return false;
    for (int c = 0; c < h; ++c) {
      if (!std::isfinite(m.basis(i, c))) return false;
    }
  }
  return true;
}

// Unscaled PMD coordinates ê_c·(θ - b) over the columns of `basis`.
void project(const PmdMatrix& basis, const PmdVector& mean, const PmdVector& glove, PmdVector& u) noexcept {
  const auto h = mean.size();
  u.resize(h);
  for (Eigen::Index c = 0; c < h; ++c) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < h; ++i) sum += basis(i, c) * (glove[i] - mean[i]);
    u[c] = sum;
  }
}

// Does model column a come before column b? key = |p·ê| (unscaled), lambda = λ.
// The completed columns (>= published) always follow the published ones.
bool comes_before(int a, int b, const PmdVector& key, const PmdVector& lambda, int published,
                  PmdOrdering ordering) noexcept {
  const bool pa = a < published;
  const bool pb = b < published;
  if (pa != pb) return pa;
  const bool key_tie = std::fabs(key[a] - key[b]) <= kPmdOrderTieTolerance;
  if (ordering == PmdOrdering::ByProjection) {
    if (!key_tie) return key[a] < key[b];
    if (lambda[a] != lambda[b]) return lambda[a] > lambda[b];
    return a < b;
  }
  if (std::fabs(lambda[a] - lambda[b]) > kPmdOrderTieTolerance) return lambda[a] > lambda[b];
  if (!key_tie) return key[a] < key[b];
  return a < b;
}

double clamp_unit(double x) noexcept { return x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x); }

// e of s for axis count j (1..H), s already checked.
void point_unchecked(const HandMotion& hm, int j, const PmdVector& s, PmdVector& e) noexcept {
  const int h = hm.dims;
  e.resize(h);
  if (j <= hm.p_tail) {
    // SC^j = (E^j, p^j): axes 0..j-2 free, the rest along p^j through e_mid^j.
    for (int k = 0; k < j - 1; ++k) e[k] = 2.0 * s[k] - 1.0;
    const double t = 2.0 * s[j - 1] - 1.0;
    for (int k = j - 1; k < h; ++k) e[k] = hm.e_mid[k] + t * hm.p[k];
  } else {
    // p^j vanishes: SC^j's last column is the unit axis j-1 (docs/HAND_MOTION.md).
    for (int k = 0; k < j; ++k) e[k] = 2.0 * s[k] - 1.0;
    for (int k = j; k < h; ++k) e[k] = hm.e_mid[k];
  }
}

Status check_s(const HandMotion& hm, int j, const PmdVector& s) noexcept {
  if (hm.dims < 1 || j < 1 || j > hm.dims || s.size() != j) return Status::InvalidArgument;
  for (int k = 0; k < j; ++k) {
    if (!(s[k] >= 0.0 && s[k] <= 1.0)) return Status::InvalidArgument;  // NaN fails too
  }
  return Status::Ok;
}

}  // namespace

Status prepare_hand_motion(const PmdModel& model, const PmdVector& glove_ini, const PmdVector& glove_goal,
                           const HandMotionOptions& options, HandMotion& out) noexcept {
  if (!valid_model(model)) return Status::InvalidArgument;
  const int h = model.dims;
  if (glove_ini.size() != h || glove_goal.size() != h || !finite_vector(glove_ini) || !finite_vector(glove_goal)) {
    return Status::InvalidArgument;
  }

  // Step 1: PMD coordinates of start and goal (model column order, unscaled; E^-1 = E^T).
  PmdVector u_ini, u_goal;
  project(model.basis, model.mean, glove_ini, u_ini);
  project(model.basis, model.mean, glove_goal, u_goal);

  // Start or goal outside W^H: grow the affected λ so that both lie in the box (on its face).
  PmdVector lambda = model.half_side;
  bool grown = false;
  std::uint32_t grown_columns = 0;
  double max_growth = 1.0;
  for (int c = 0; c < h; ++c) {
    const double need = std::fmax(std::fabs(u_ini[c]), std::fabs(u_goal[c]));
    if (need > lambda[c]) {
      max_growth = std::fmax(max_growth, need / lambda[c]);
      lambda[c] = need;
      grown = true;
      grown_columns |= 1u << c;
    }
  }
  PmdVector ei(h), eg(h), d(h);
  for (int c = 0; c < h; ++c) {
    ei[c] = u_ini[c] / lambda[c];  // |u| <= λ, so |e| <= 1 exactly
    eg[c] = u_goal[c] / lambda[c];
    d[c] = eg[c] - ei[c];
  }
  const bool same = (glove_goal - glove_ini).cwiseAbs().maxCoeff() <= kHandMotionSamePosture;

  // Step 2: the chord P of the line e_ini + α d through the cube [-1, 1]^H. Per axis
  // the two face crossings; α_min is the greatest of the lower ones (the greatest
  // negative α), α_max the smallest of the upper ones. Axes parallel to the line are skipped.
  PmdVector e_min = ei, e_max = ei, e_mid = ei, p = PmdVector::Zero(h);
  double alpha_min = 0.0, alpha_max = 0.0, s_ini = 0.5, s_goal = 0.5;
  if (!same) {
    alpha_min = -std::numeric_limits<double>::infinity();
    alpha_max = std::numeric_limits<double>::infinity();
    for (int c = 0; c < h; ++c) {
      if (d[c] == 0.0) continue;
      const double a1 = (-1.0 - ei[c]) / d[c];
      const double a2 = (1.0 - ei[c]) / d[c];
      alpha_min = std::fmax(alpha_min, std::fmin(a1, a2));
      alpha_max = std::fmin(alpha_max, std::fmax(a1, a2));
    }
    // Start and goal are in the box: α_min <= 0 and α_max >= 1 (kept so under rounding).
    alpha_min = std::fmin(alpha_min, 0.0);
    alpha_max = std::fmax(alpha_max, 1.0);
    for (int c = 0; c < h; ++c) {
      e_min[c] = clamp_unit(ei[c] + alpha_min * d[c]);
      e_max[c] = clamp_unit(ei[c] + alpha_max * d[c]);
      e_mid[c] = 0.5 * (e_min[c] + e_max[c]);
      p[c] = 0.5 * (e_max[c] - e_min[c]);
    }
    s_ini = -alpha_min / (alpha_max - alpha_min);
    s_goal = (1.0 - alpha_min) / (alpha_max - alpha_min);
  }

  // Step 3: order the axes by |p·ê_c| in unscaled coordinates (λ_c |p_c|), smallest
  // first, or by box size; insertion sort, so equal keys keep a fixed order.
  PmdVector key(h);
  for (int c = 0; c < h; ++c) key[c] = std::fabs(p[c]) * lambda[c];
  std::array<int, kMaxPmdDims> order{};
  for (int i = 0; i < h; ++i) {
    const int x = i;
    int k = i;
    while (k > 0 && comes_before(x, order[static_cast<std::size_t>(k - 1)], key, lambda, model.published,
                                 options.ordering)) {
      order[static_cast<std::size_t>(k)] = order[static_cast<std::size_t>(k - 1)];
      --k;
    }
    order[static_cast<std::size_t>(k)] = x;
  }

  // Permute: columns of E with λ and the coordinates; b stays (the paper's b <- Rb is a misprint).
  out.dims = h;
  out.ordering = options.ordering;
  out.order = order;
  out.frame = model;
  out.scaled_axes.resize(h, h);
  out.e_ini.resize(h);
  out.e_goal.resize(h);
  out.e_min.resize(h);
  out.e_max.resize(h);
  out.e_mid.resize(h);
  out.p.resize(h);
  out.p_tail = 0;
  for (int i = 0; i < h; ++i) {
    const int c = order[static_cast<std::size_t>(i)];
    out.frame.basis.col(i) = model.basis.col(c);
    out.frame.half_side[i] = lambda[c];
    out.scaled_axes.col(i) = lambda[c] * model.basis.col(c);
    out.e_ini[i] = ei[c];
    out.e_goal[i] = eg[c];
    out.e_min[i] = e_min[c];
    out.e_max[i] = e_max[c];
    out.e_mid[i] = e_mid[c];
    out.p[i] = p[c];
    if (std::fabs(p[c]) > kHandMotionVanishing) out.p_tail = i + 1;
  }
  out.alpha_min = alpha_min;
  out.alpha_max = alpha_max;
  out.s_ini = s_ini;
  out.s_goal = s_goal;
  out.same_posture = same;
  out.box_grown = grown;
  out.grown_columns = grown_columns;
  out.max_growth = max_growth;
  return Status::Ok;
}

Status hand_motion_point(const HandMotion& hm, int j, const PmdVector& s, PmdVector& e) noexcept {
  const Status st = check_s(hm, j, s);
  if (st != Status::Ok) return st;
  point_unchecked(hm, j, s, e);
  return Status::Ok;
}

void hand_motion_glove_of(const HandMotion& hm, const PmdVector& e, PmdVector& glove) noexcept {
  const int h = hm.dims;
  glove.resize(h);
  for (int i = 0; i < h; ++i) {
    double sum = hm.frame.mean[i];
    for (int k = 0; k < h; ++k) sum += hm.scaled_axes(i, k) * e[k];
    glove[i] = sum;
  }
}

void hand_motion_point_of(const HandMotion& hm, const PmdVector& glove, PmdVector& e) noexcept {
  project(hm.frame.basis, hm.frame.mean, glove, e);
  for (int k = 0; k < hm.dims; ++k) e[k] /= hm.frame.half_side[k];
}

Status hand_motion_sample(const HandMotion& hm, int j, const PmdVector& s, PmdVector& glove, HandVector& hand,
                          int* bad_dof) noexcept {
  if (bad_dof != nullptr) *bad_dof = -1;
  PmdVector e;
  const Status st = hand_motion_point(hm, j, s, e);
  if (st != Status::Ok) return st;
  hand_motion_glove_of(hm, e, glove);
  hand_from_glove(hm.frame, glove, hand);
  for (int dof = 0; dof < kHandDofs; ++dof) {
    if (!(hand[dof] >= -kHandRangeTolerance && hand[dof] <= 1.0 + kHandRangeTolerance)) {
      if (bad_dof != nullptr) *bad_dof = dof;
      return Status::OutOfRange;
    }
  }
  return Status::Ok;
}

Status hand_motion_draw(const HandMotion& hm, int j, Rng& rng, PmdVector& s, PmdVector& glove, HandVector& hand,
                        int* bad_dof) noexcept {
  if (hm.dims < 1 || j < 1 || j > hm.dims) return Status::InvalidArgument;
  s.resize(j);
  for (int k = 0; k < j; ++k) s[k] = rng.uniform();
  return hand_motion_sample(hm, j, s, glove, hand, bad_dof);
}

Status hand_motion_locate(const HandMotion& hm, int j, const PmdVector& glove, PmdVector& s,
                          double* residual) noexcept {
  const int h = hm.dims;
  if (h < 1 || j < 1 || j > h || glove.size() != h) return Status::InvalidArgument;
  PmdVector e;
  hand_motion_point_of(hm, glove, e);
  s.resize(j);
  if (j <= hm.p_tail) {
    for (int k = 0; k < j - 1; ++k) s[k] = 0.5 * (e[k] + 1.0);
    double num = 0.0, den = 0.0;
    for (int k = j - 1; k < h; ++k) {
      num += (e[k] - hm.e_mid[k]) * hm.p[k];
      den += hm.p[k] * hm.p[k];
    }
    s[j - 1] = 0.5 * (num / den + 1.0);
  } else {
    for (int k = 0; k < j; ++k) s[k] = 0.5 * (e[k] + 1.0);
  }
  if (residual != nullptr) {
    PmdVector back_e, back;
    point_unchecked(hm, j, s, back_e);
    hand_motion_glove_of(hm, back_e, back);
    *residual = (back - glove).cwiseAbs().maxCoeff();
  }
  return Status::Ok;
}

}  // namespace handplan
