#include "pmd_fit.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "json_reader.hpp"

namespace handplan::io {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return std::string();
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream ss(line);
  while (std::getline(ss, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();  // a trailing empty field
  return out;
}

bool skipped(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}

}  // namespace

PostureTable read_posture_csv(std::istream& in, const std::string& source) {
  PostureTable table;
  std::vector<double> values;
  std::string line;
  long line_no = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (skipped(line)) continue;
    const std::vector<std::string> fields = split_fields(line);
    const std::string where = source + ":" + std::to_string(line_no);
    if (header) {
      for (const std::string& f : fields) {
        if (f.empty()) throw LoadError(where + ": header: an empty coordinate name");
      }
      table.names = fields;
      header = false;
      continue;
    }
    if (fields.size() != table.names.size()) {
      throw LoadError(where + ": expected " + std::to_string(table.names.size()) + " values (one per header column), got " +
                      std::to_string(fields.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const char* text = fields[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text, &end);
      if (fields[c].empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
        throw LoadError(where + ": column '" + table.names[c] + "': expected a finite number, got '" + fields[c] + "'");
      }
      values.push_back(v);
    }
  }
  if (header) throw LoadError(source + ": no header row (coordinate names)");
  const auto h = static_cast<Eigen::Index>(table.names.size());
  const auto n = static_cast<Eigen::Index>(values.size() / table.names.size());
  table.samples.resize(n, h);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < h; ++c) table.samples(r, c) = values[static_cast<std::size_t>(r * h + c)];
  return table;
}

PostureTable read_posture_csv_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LoadError(path + ": cannot open the file");
  return read_posture_csv(in, path);
}

PmdFit fit_pmd(const Eigen::MatrixXd& samples, const PmdFitOptions& options) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index h = samples.cols();
  if (h < 1) throw std::invalid_argument("fit_pmd: no coordinates");
  if (n < h + 1) {
    throw std::invalid_argument("fit_pmd: " + std::to_string(n) + " samples for " + std::to_string(h) +
                                " coordinates; need at least " + std::to_string(h + 1));
  }
  if (!samples.allFinite()) throw std::invalid_argument("fit_pmd: non-finite sample values");
  if (!(options.inside_target > 0.0 && options.inside_target <= 1.0)) {
    throw std::invalid_argument("fit_pmd: inside_target must be in (0, 1]");
  }

  PmdFit fit;
  fit.samples = static_cast<std::size_t>(n);
  fit.mean = samples.colwise().mean().transpose();
  const Eigen::MatrixXd centred = samples.rowwise() - fit.mean.transpose();
  const Eigen::MatrixXd covariance = (centred.transpose() * centred) / static_cast<double>(n - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  if (eig.info() != Eigen::Success) throw std::runtime_error("fit_pmd: the eigen-decomposition failed");

  // Eigen sorts ascending: reverse to decreasing variance; canonical signs.
  fit.columns.resize(h, h);
  fit.std_devs.resize(h);
  for (Eigen::Index i = 0; i < h; ++i) {
    const Eigen::Index src = h - 1 - i;
    Eigen::VectorXd col = eig.eigenvectors().col(src);
    Eigen::Index largest = 0;
    for (Eigen::Index r = 1; r < h; ++r) {
      if (std::fabs(col[r]) > std::fabs(col[largest])) largest = r;
    }
    if (col[largest] < 0.0) col = -col;
    fit.columns.col(i) = col;
    fit.std_devs[i] = std::sqrt(std::max(eig.eigenvalues()[src], 0.0));
  }

  // One common c: per sample, the c that just holds it; take the target quantile.
  // σ is floored so that a direction without variance keeps a positive half-side.
  const double floor = 1e-9 * std::max(fit.std_devs[0], 1e-300);
  const Eigen::VectorXd sigma = fit.std_devs.cwiseMax(floor);
  const Eigen::MatrixXd y = centred * fit.columns;  // N x H, PMD coordinates
  std::vector<double> need(static_cast<std::size_t>(n));
  for (Eigen::Index r = 0; r < n; ++r) need[static_cast<std::size_t>(r)] = (y.row(r).transpose().cwiseAbs().cwiseQuotient(sigma)).maxCoeff();
  const auto k = static_cast<std::size_t>(std::ceil(options.inside_target * static_cast<double>(n) - 1e-9));
  std::vector<double> sorted = need;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(k, 1) - 1), sorted.end());
  fit.scale = sorted[std::max<std::size_t>(k, 1) - 1];
  // A relative 1e-12 more, so that the sample that sets c counts as inside whatever
  // the rounding of a later |ê_i·(x - b)| <= λ_i check.
  fit.half_sides = (fit.scale * (1.0 + 1e-12)) * sigma;

  std::size_t inside = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    if ((y.row(r).transpose().cwiseAbs().array() <= fit.half_sides.array()).all()) ++inside;
  }
  fit.inside_fraction = static_cast<double>(inside) / static_cast<double>(n);
  return fit;
}

nlohmann::json pmd_fit_json(const PmdFit& fit, const std::vector<std::string>& names, const PmdFitOptions& options) {
  const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json columns = nlohmann::json::array();
  for (Eigen::Index i = 0; i < fit.columns.cols(); ++i) columns.push_back(vec(fit.columns.col(i)));
  nlohmann::json out;
  out["format"] = "handplan-pmd-fit/1";
  out["coordinates"] = names;
  out["samples"] = fit.samples;
  out["mean"] = vec(fit.mean);
  out["columns"] = columns;
  out["half_sides"] = vec(fit.half_sides);
  out["std_devs"] = vec(fit.std_devs);
  out["scale"] = fit.scale;
  out["inside_target"] = options.inside_target;
  out["inside_fraction"] = fit.inside_fraction;
  return out;
}

}  // namespace handplan::io
