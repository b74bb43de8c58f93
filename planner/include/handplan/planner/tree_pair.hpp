// The two trees of a bidirectional RRT (RRT-Connect, PMD-Connect) in one
// static buffer: tree 0 grows from the start at the front, tree 1 from the
// goal at the back, so either can take what the other leaves. Each node keeps
// its configuration and its parent's index in the same tree (-1: the root).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "handplan/geometry/types.hpp"

namespace handplan {

template <int MaxNodes>
class TreePair {
 public:
  // Both trees reduced to their roots.
  void reset(const DofVector& start, const DofVector& goal) noexcept {
    q_[slot(0, 0)] = start;
    parent_[slot(0, 0)] = -1;
    q_[slot(1, 0)] = goal;
    parent_[slot(1, 0)] = -1;
    size_ = {1, 1};
  }
  void clear() noexcept { size_ = {0, 0}; }

  int size(int tree) const noexcept { return size_[static_cast<std::size_t>(tree)]; }
  int total() const noexcept { return size_[0] + size_[1]; }
  bool full() const noexcept { return total() >= MaxNodes; }
  const DofVector& node(int tree, int i) const noexcept { return q_[slot(tree, i)]; }
  int parent(int tree, int i) const noexcept { return parent_[slot(tree, i)]; }

  // Appends x to `tree` under its node `parent`; the caller checks full().
  int add(int tree, const DofVector& x, int parent) noexcept {
    const int i = size_[static_cast<std::size_t>(tree)]++;
    q_[slot(tree, i)] = x;
    parent_[slot(tree, i)] = parent;
    return i;
  }

  // The node of `tree` nearest to q (Euclidean; the first of equals).
  int nearest(int tree, const DofVector& q) const noexcept {
    int best = 0;
    double best_sq = std::numeric_limits<double>::infinity();
    for (int i = 0; i < size(tree); ++i) {
      const double d = (q_[slot(tree, i)] - q).squaredNorm();
      if (d < best_sq) {
        best_sq = d;
        best = i;
      }
    }
    return best;
  }

  // The path start .. meet0 along tree 0, then tree 1 from meet1's parent to
  // the goal (meet1 holds meet0's configuration). False when it does not fit
  // in `path` (its capacity).
  template <class Path>
  bool write_path(int meet0, int meet1, Path& path) const noexcept {
    std::size_t from_start = 0;
    std::size_t to_goal = 0;
    for (int i = meet0; i >= 0; i = parent(0, i)) ++from_start;
    for (int i = parent(1, meet1); i >= 0; i = parent(1, i)) ++to_goal;
    if (!path.resize(from_start + to_goal)) return false;
    std::size_t w = from_start;
    for (int i = meet0; i >= 0; i = parent(0, i)) path[--w] = node(0, i);
    w = from_start;
    for (int i = parent(1, meet1); i >= 0; i = parent(1, i)) path[w++] = node(1, i);
    return true;
  }

  // Where node i of `tree` lives in the buffer: for arrays a planner keeps
  // beside the trees, one entry per node.
  static constexpr std::size_t slot(int tree, int i) noexcept {
    return static_cast<std::size_t>(tree == 0 ? i : MaxNodes - 1 - i);
  }

 private:

  std::array<DofVector, MaxNodes> q_{};
  std::array<std::int32_t, MaxNodes> parent_{};
  std::array<int, 2> size_{};
};

}  // namespace handplan
