// PMD fitting (host only): PCA of hand postures into the frame the PMD model
// uses (mean b, columns by decreasing variance, half-sides λ of a box that
// holds a chosen fraction of the samples). Used by tools/fit/fit_pmd.cpp.
// See docs/PMD_MODEL.md ("Fitting").
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace handplan::io {

// Hand postures: one row per sample, one column per normalized glove coordinate.
struct PostureTable {
  std::vector<std::string> names;  // from the header row
  Eigen::MatrixXd samples;         // N x H
};

// CSV: a header row of coordinate names, then one row of numbers per sample.
// Blank lines and lines starting with '#' are skipped. Throws LoadError naming
// `source`, the line and the column on malformed input.
PostureTable read_posture_csv(std::istream& in, const std::string& source);
PostureTable read_posture_csv_file(const std::string& path);

struct PmdFitOptions {
  double inside_target = 0.95;  // fraction of the samples the box must hold, (0, 1]
};

struct PmdFit {
  Eigen::VectorXd mean;        // b (H)
  Eigen::MatrixXd columns;     // H x H, orthonormal; column i = ê_i, by decreasing variance,
                               // each with its largest-|.| entry positive
  Eigen::VectorXd std_devs;    // σ_i, the samples' standard deviation along ê_i
  Eigen::VectorXd half_sides;  // λ_i = scale * max(σ_i, 1e-9 σ_1) * (1 + 1e-12)
  double scale = 0.0;          // the common factor c
  double inside_fraction = 0.0;  // samples with |ê_i·(x - b)| <= λ_i for every i, / N
  std::size_t samples = 0;
};

// PCA by the eigen-decomposition of the sample covariance (1/(N-1)); λ_i = c σ_i
// with ONE c for all axes (the paper: sides proportional to σ), the smallest c
// for which at least inside_target of the samples lie inside the box: the
// ceil(target N)-th smallest of the per-sample max_i |y_i| / σ_i.
// Throws std::invalid_argument for fewer than H + 1 samples, non-finite values
// or a target outside (0, 1].
PmdFit fit_pmd(const Eigen::MatrixXd& samples, const PmdFitOptions& options = {});

// {"format": "handplan-pmd-fit/1", "coordinates", "samples", "mean", "columns"
// (list of columns, H entries each), "half_sides", "std_devs", "scale",
// "inside_target", "inside_fraction"}.
nlohmann::json pmd_fit_json(const PmdFit& fit, const std::vector<std::string>& names,
                            const PmdFitOptions& options = {});

}  // namespace handplan::io
