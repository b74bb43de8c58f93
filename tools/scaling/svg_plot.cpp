// The study's plot, written by hand as SVG 1.1: three panels (median time,
// median checks, success rate) over the number of obstacles on a log2 axis.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <string>

#include "scaling_study.hpp"
#include "svg.hpp"

namespace handplan::scaling {
namespace {

using svg::esc;
using svg::fmt;

constexpr double kWidth = 1260, kHeight = 480;
constexpr double kLeft = 80, kTop = 64, kPlotW = 300, kPlotH = 280, kPanelStep = 410;

const char* dash(int arm_index) {
  static const char* const d[] = {"none", "7,4", "2,3", "10,3,2,3"};
  return d[arm_index % 4];
}

struct Panel {
  std::string title, y_label;
  bool log_y = true;
  double (*value)(const ScalingRow&);
};

// Axis range: decades around the positive finite values (log), or 0..1.
void y_range(const Panel& p, const std::vector<ScalingRow>& rows, double& lo, double& hi) {
  if (!p.log_y) {
    lo = 0.0;
    hi = 1.0;
    return;
  }
  std::vector<double> values;
  for (const auto& r : rows) values.push_back(p.value(r));
  const svg::LogAxis axis = svg::log_axis(values);
  lo = axis.lo;
  hi = axis.hi;
}

}  // namespace

void write_svg(const std::vector<ScalingRow>& rows, const std::string& title, std::ostream& out) {
  // Series in order of first appearance; planners and arms numbered the same way.
  std::vector<std::pair<std::string, std::string>> series;  // (planner, arm)
  std::vector<std::string> planners, arms;
  std::vector<int> counts;
  for (const auto& r : rows) {
    if (std::find(series.begin(), series.end(), std::pair{r.planner, r.arm}) == series.end()) series.push_back({r.planner, r.arm});
    if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
    if (std::find(arms.begin(), arms.end(), r.arm) == arms.end()) arms.push_back(r.arm);
    if (std::find(counts.begin(), counts.end(), r.obstacles) == counts.end()) counts.push_back(r.obstacles);
  }
  std::sort(counts.begin(), counts.end());
  const double x_lo = counts.empty() ? 0.0 : std::log2(std::max(1, counts.front()));
  const double x_hi = counts.empty() ? 1.0 : std::log2(std::max(1, counts.back()));
  auto px = [&](double x0, int n) {
    if (x_hi <= x_lo) return x0 + 0.5 * kPlotW;
    return x0 + (std::log2(std::max(1, n)) - x_lo) / (x_hi - x_lo) * kPlotW;
  };

  const Panel panels[] = {
      {"Median planning time", "ms (log)", true, [](const ScalingRow& r) { return r.median_time_us / 1000.0; }},
      {"Median collision checks", "checks (log)", true, [](const ScalingRow& r) { return r.median_checks; }},
      {"Success rate", "solved / runs", false, [](const ScalingRow& r) { return r.success_rate; }},
  };

  svg::begin(out, kWidth, kHeight, title);

  for (int pi = 0; pi < 3; ++pi) {
    const Panel& p = panels[pi];
    const double x0 = kLeft + pi * kPanelStep, y0 = kTop;
    double lo = 0, hi = 1;
    y_range(p, rows, lo, hi);
    auto py = [&](double v) {
      const double t = p.log_y ? (std::log10(v) - lo) / (hi - lo) : (v - lo) / (hi - lo);
      return y0 + kPlotH - t * kPlotH;
    };
    out << "<g class=\"panel\">\n"
        << "<text x=\"" << x0 + kPlotW / 2 << "\" y=\"" << y0 - 12 << "\" text-anchor=\"middle\" font-size=\"14\">"
        << esc(p.title) << "</text>\n"
        << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << kPlotW << "\" height=\"" << kPlotH
        << "\" fill=\"none\" stroke=\"black\"/>\n";
    // x ticks at the counts (log2 axis).
    for (int n : counts) {
      const double x = px(x0, n);
      out << "<line x1=\"" << fmt(x) << "\" y1=\"" << y0 + kPlotH << "\" x2=\"" << fmt(x) << "\" y2=\"" << y0 + kPlotH + 5
          << "\" stroke=\"black\"/>\n"
          << "<line x1=\"" << fmt(x) << "\" y1=\"" << y0 << "\" x2=\"" << fmt(x) << "\" y2=\"" << y0 + kPlotH
          << "\" stroke=\"#dddddd\"/>\n"
          << "<text x=\"" << fmt(x) << "\" y=\"" << y0 + kPlotH + 18 << "\" text-anchor=\"middle\">" << n << "</text>\n";
    }
    out << "<text x=\"" << x0 + kPlotW / 2 << "\" y=\"" << y0 + kPlotH + 36
        << "\" text-anchor=\"middle\">obstacles in the scene (log2)</text>\n";
    // y ticks: decades, or quarters.
    const int steps = p.log_y ? static_cast<int>(hi - lo) : 4;
    for (int k = 0; k <= steps; ++k) {
      const double v = p.log_y ? std::pow(10.0, lo + k) : lo + k * (hi - lo) / 4;
      const double y = py(v);
      const std::string label = p.log_y ? svg::decade_label(v) : svg::linear_label(v);
      out << "<line x1=\"" << x0 - 5 << "\" y1=\"" << fmt(y) << "\" x2=\"" << x0 << "\" y2=\"" << fmt(y)
          << "\" stroke=\"black\"/>\n"
          << "<line x1=\"" << x0 << "\" y1=\"" << fmt(y) << "\" x2=\"" << x0 + kPlotW << "\" y2=\"" << fmt(y)
          << "\" stroke=\"#dddddd\"/>\n"
          << "<text x=\"" << x0 - 8 << "\" y=\"" << fmt(y + 4) << "\" text-anchor=\"end\">" << label << "</text>\n";
    }
    out << "<text transform=\"translate(" << x0 - 58 << "," << y0 + kPlotH / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
        << esc(p.y_label) << "</text>\n";
    // One polyline per (planner, arm), points left to right; values a log axis cannot show are left out.
    for (const auto& [planner, arm] : series) {
      const int pidx = static_cast<int>(std::find(planners.begin(), planners.end(), planner) - planners.begin());
      const int aidx = static_cast<int>(std::find(arms.begin(), arms.end(), arm) - arms.begin());
      std::vector<std::pair<double, double>> pts;
      for (int n : counts) {
        for (const auto& r : rows) {
          if (r.planner != planner || r.arm != arm || r.obstacles != n) continue;
          const double v = p.value(r);
          if (!std::isfinite(v) || (p.log_y && v <= 0)) continue;
          pts.push_back({px(x0, n), py(v)});
        }
      }
      out << "<polyline class=\"series\" data-planner=\"" << esc(planner) << "\" data-arm=\"" << esc(arm)
          << "\" fill=\"none\" stroke=\"" << svg::planner_colour(planner, pidx) << "\" stroke-width=\"2\" stroke-dasharray=\""
          << dash(aidx) << "\" points=\"";
      for (std::size_t i = 0; i < pts.size(); ++i) out << (i ? " " : "") << fmt(pts[i].first) << "," << fmt(pts[i].second);
      out << "\"/>\n";
      for (const auto& [x, y] : pts) {
        out << "<circle cx=\"" << fmt(x) << "\" cy=\"" << fmt(y) << "\" r=\"3\" fill=\"" << svg::planner_colour(planner, pidx)
            << "\"/>\n";
      }
    }
    out << "</g>\n";
  }
  // Legend: colour = planner, dash = arm.
  double lx = kLeft;
  const double ly = kTop + kPlotH + 70;
  out << "<g class=\"legend\">\n";
  for (const auto& [planner, arm] : series) {
    const int pidx = static_cast<int>(std::find(planners.begin(), planners.end(), planner) - planners.begin());
    const int aidx = static_cast<int>(std::find(arms.begin(), arms.end(), arm) - arms.begin());
    out << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 30 << "\" y2=\"" << ly << "\" stroke=\""
        << svg::planner_colour(planner, pidx) << "\" stroke-width=\"2\" stroke-dasharray=\"" << dash(aidx) << "\"/>\n"
        << "<text x=\"" << lx + 36 << "\" y=\"" << ly + 4 << "\">" << esc(planner + " / " + arm) << "</text>\n";
    lx += 170;
    if (lx > kWidth - 170) lx = kLeft;
  }
  out << "</g>\n";
  svg::end(out);
}

}  // namespace handplan::scaling
