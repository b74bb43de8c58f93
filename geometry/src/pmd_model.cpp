#include "handplan/geometry/pmd_model.hpp"

#include <cmath>
#include <limits>

#include <Eigen/QR>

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
  glove.setConstant(pmd.dims, std::numeric_limits<double>::quiet_NaN());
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

void project_onto_map(const PmdModel& pmd, const HandVector& hand_norm, PmdVector& glove) noexcept {
  PmdVector num = PmdVector::Zero(pmd.dims), den = PmdVector::Zero(pmd.dims);
  for (int d = 0; d < kHandDofs; ++d) {
    const auto i = static_cast<std::size_t>(d);
    const int c = pmd.coordinate[i];
    if (c < 0) continue;
    num[c] += pmd.gain[i] * (hand_norm[d] - pmd.offset[i]);
    den[c] += pmd.gain[i] * pmd.gain[i];
  }
  glove.resize(pmd.dims);
  for (int c = 0; c < pmd.dims; ++c) glove[c] = den[c] > 0.0 ? num[c] / den[c] : 0.0;
}

namespace {

bool finite(double x) noexcept { return std::isfinite(x); }

bool valid_map(const PmdHandMap& map, int dims) noexcept {
  std::array<bool, kMaxPmdDims> driven{};
  for (int d = 0; d < kHandDofs; ++d) {
    const auto i = static_cast<std::size_t>(d);
    const int c = map.coordinate[i];
    if (c < -1 || c >= dims || !finite(map.offset[i])) return false;
    if (c >= 0) {
      if (!finite(map.gain[i]) || map.gain[i] == 0.0) return false;
      driven[static_cast<std::size_t>(c)] = true;
    }
  }
  for (int c = 0; c < dims; ++c) {
    if (!driven[static_cast<std::size_t>(c)]) return false;
  }
  return true;
}

bool valid_data(const PmdPublishedData& in) noexcept {
  const int h = in.dims;
  const int k = in.published;
  if (h < 1 || h > kMaxPmdDims || k < 1 || k > h) return false;
  if (in.mean.size() != h || in.columns.rows() != h || in.columns.cols() != k || in.full_side.size() != k) return false;
  for (int i = 0; i < h; ++i) {
    if (!finite(in.mean[i])) return false;
    for (int j = 0; j < k; ++j) {
      if (!finite(in.columns(i, j))) return false;
    }
  }
  int previous = 0;
  for (int j = 0; j < k; ++j) {
    const int idx = in.pca_index[static_cast<std::size_t>(j)];
    if (idx <= previous || idx > h) return false;
    previous = idx;
    if (!finite(in.full_side[j]) || !(in.full_side[j] > 0.0)) return false;
  }
  return valid_map(in.map, h);
}

// λ for the 1-based PCA index m, from the published (index, λ) pairs: geometric
// interpolation between the nearest published neighbours, extrapolation beyond
// the ends with the ratio per index of the nearest gap.
double interpolated_half_side(const PmdPublishedData& in, int m) noexcept {
  const int k = in.published;
  const auto index = [&](int j) { return static_cast<double>(in.pca_index[static_cast<std::size_t>(j)]); };
  const auto half = [&](int j) { return 0.5 * in.full_side[j]; };
  if (k == 1) return half(0);
  // The gap (lo, lo + 1) of published columns that holds or is nearest to m.
  int lo = 0;
  while (lo + 2 < k && in.pca_index[static_cast<std::size_t>(lo + 1)] < m) ++lo;
  const double per_index = std::log(half(lo + 1) / half(lo)) / (index(lo + 1) - index(lo));
  return half(lo) * std::exp(per_index * (static_cast<double>(m) - index(lo)));
}

}  // namespace

Status pmd_model_from_published(const PmdPublishedData& data, PmdModel& model, PmdBuildReport* report) noexcept {
  if (!valid_data(data)) return Status::InvalidArgument;
  const int h = data.dims;
  const int k = data.published;

  // 1. Handplan's convention: a flipped coordinate's value p becomes 1 - p.
  // a = the first H columns of [E_k | I_H].
  PmdVector mean(h);
  PmdMatrix a(h, h);
  a.setZero();
  for (int i = 0; i < h; ++i) {
    const bool flip = data.flip[static_cast<std::size_t>(i)];
    mean[i] = flip ? 1.0 - data.mean[i] : data.mean[i];
    for (int j = 0; j < k; ++j) a(i, j) = flip ? -data.columns(i, j) : data.columns(i, j);
    if (k + i < h) a(i, k + i) = 1.0;
  }

  // 2. Householder QR of [E_k | I_H]: Q's first k columns span E_k (re-orthonormalized),
  // the others complete the basis. Q = H_0 ... H_{H-1} and reflector i is made from
  // column i alone, so the trailing k columns of I_H never matter: the QR runs on the
  // square H x H block, where Eigen's blocked QR applies no block reflector to trailing
  // columns (that step would heap-allocate). Fixed-max sizes: nothing allocates.
  Eigen::HouseholderQR<PmdMatrix> qr(h, h);
  qr.compute(a);
  PmdMatrix q(h, h);
  q = qr.householderQ();

  double deviation = 0.0;
  for (int j = 0; j < k; ++j) {
    if (q.col(j).dot(a.col(j)) < 0.0) q.col(j) = -q.col(j);
    deviation = std::fmax(deviation, (q.col(j) - a.col(j)).cwiseAbs().maxCoeff());
  }
  for (int j = k; j < h; ++j) {
    int largest = 0;  // first index of the largest |entry|
    for (int i = 1; i < h; ++i) {
      if (std::fabs(q(i, j)) > std::fabs(q(largest, j))) largest = i;
    }
    if (q(largest, j) < 0.0) q.col(j) = -q.col(j);
  }
  PmdMatrix gram(h, h);
  gram.noalias() = q.transpose() * q;
  gram -= PmdMatrix::Identity(h, h);
  const double ortho = gram.cwiseAbs().maxCoeff();
  if (report != nullptr) {
    report->max_published_deviation = deviation;
    report->orthonormality_error = ortho;
  }
  if (!(deviation <= kPmdPublishedTolerance)) return Status::InvalidArgument;
  if (!(ortho <= 1e-12)) return Status::NumericalFailure;

  // 3. Half-sides: published ones from the data, the missing PCA indices interpolated.
  PmdVector half_side(h);
  for (int j = 0; j < k; ++j) half_side[j] = 0.5 * data.full_side[j];
  int next = k;
  for (int m = 1, j = 0; m <= h; ++m) {
    if (j < k && data.pca_index[static_cast<std::size_t>(j)] == m) {
      ++j;
      continue;
    }
    half_side[next++] = interpolated_half_side(data, m);
  }

  model.dims = h;
  model.published = k;
  model.basis = q;
  model.mean = mean;
  model.half_side = half_side;
  model.coordinate = data.map.coordinate;
  model.gain = data.map.gain;
  model.offset = data.map.offset;
  return Status::Ok;
}

PmdHandMap sah_glove_hand_map() noexcept {
  // Hand DOF (docs/FORMATS.md order) -> glove coordinate; -1: held at its offset.
  constexpr std::array<int, kHandDofs> kCoordinate = {
      0,   // thumb_rotation   = 1 - g0
      0,   // thumb_abduction  = g0
      1,   // thumb_proximal
      2,   // thumb_medial
      3,   // index_abduction
      4,   // index_proximal
      5,   // index_medial
      -1,  // middle_abduction = 0.5 (its centre, 0°)
      6,   // middle_proximal
      7,   // middle_medial
      8,   // ring_abduction
      9,   // ring_proximal
      10,  // ring_medial
  };
  PmdHandMap map;
  map.coordinate = kCoordinate;
  for (std::size_t d = 0; d < map.gain.size(); ++d) {
    map.gain[d] = 1.0;
    map.offset[d] = 0.0;
  }
  map.gain[0] = -1.0;  // thumb_rotation: normalized values of the two thumb joints sum to 1
  map.offset[0] = 1.0;
  map.gain[7] = 0.0;
  map.offset[7] = 0.5;
  return map;
}

std::array<bool, kMaxPmdDims> sah_glove_kautham_flip() noexcept {
  // Thumb(=Thumb-Base), T-Prox, T-Med, I-Base, I-Prox, I-Med, M-Prox, M-Med, R-Base, R-Prox, R-Med:
  // every flexion coordinate; coordinate 0 is thumb_abduction's value, which Kautham does not flip.
  std::array<bool, kMaxPmdDims> flip{};
  constexpr std::array<bool, kSahGloveDims> kFlip = {false, true, true, false, true, true,
                                                     true,  true, false, true, true};
  for (std::size_t i = 0; i < kFlip.size(); ++i) flip[i] = kFlip[i];
  return flip;
}

}  // namespace handplan
