#include "bench_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "json_reader.hpp"
#include "svg.hpp"

namespace handplan::io {
namespace {

using svg::esc;
using svg::fmt;

constexpr double kLeft = 80, kTop = 64, kPlotH = 280, kGap = 110, kSlot = 26, kGroupPad = 24;

double number(const nlohmann::json& row, const char* key) {
  return row.contains(key) && row[key].is_number() ? row[key].get<double>() : std::nan("");
}

std::string text(const nlohmann::json& row, const char* key) {
  const auto it = row.find(key);
  if (it == row.end() || !it->is_string()) return "?";
  return it->get_ref<const std::string&>();
}

// A series: the planner, with its edge mode when there is one.
std::string series_name(const nlohmann::json& row) {
  std::string name = text(row, "planner");
  const std::string mode = text(row, "mode");
  if (mode != "?") name += " (" + mode + ")";
  return name;
}

}  // namespace

void write_bench_svg(const nlohmann::json& rows, const std::string& title, std::ostream& out) {
  std::vector<std::string> scenarios, series, planners;
  for (const auto& r : rows) {
    const std::string sc = text(r, "scenario"), se = series_name(r), pl = text(r, "planner");
    if (std::find(scenarios.begin(), scenarios.end(), sc) == scenarios.end()) scenarios.push_back(sc);
    if (std::find(series.begin(), series.end(), se) == series.end()) series.push_back(se);
    if (std::find(planners.begin(), planners.end(), pl) == planners.end()) planners.push_back(pl);
  }
  // A group is wide enough for its marks and for its scenario's name under them (~7 px a character).
  std::size_t longest = 0;
  for (const auto& sc : scenarios) longest = std::max(longest, sc.size());
  const double group_w = std::max(static_cast<double>(series.size()) * kSlot + kGroupPad, 7.0 * static_cast<double>(longest) + 16);
  const double plot_w = std::max(260.0, group_w * static_cast<double>(scenarios.size()));
  const double width = kLeft + 2 * plot_w + kGap + 40;
  const double legend_rows = std::ceil(static_cast<double>(series.size()) / 4.0);
  const double height = kTop + kPlotH + 80 + 20 * legend_rows;

  struct Panel {
    const char* title;
    const char* y_label;
    const char* key;      // the median
    const char* whisker;  // the upper whisker, or nullptr
    double scale;
  };
  const Panel panels[] = {{"Planning time: median, whisker to p95", "ms (log)", "median_us", "p95_us", 1e-3},
                          {"Collision checks: median", "checks (log)", "median_checks", nullptr, 1.0}};

  svg::begin(out, width, height, title);
  for (int pi = 0; pi < 2; ++pi) {
    const Panel& p = panels[pi];
    const double x0 = kLeft + pi * (plot_w + kGap), y0 = kTop;
    std::vector<double> values;
    for (const auto& r : rows) {
      values.push_back(number(r, p.key) * p.scale);
      if (p.whisker) values.push_back(number(r, p.whisker) * p.scale);
    }
    const svg::LogAxis axis = svg::log_axis(values);
    auto py = [&](double v) { return y0 + kPlotH - (std::log10(v) - axis.lo) / (axis.hi - axis.lo) * kPlotH; };
    out << "<g class=\"panel\">\n"
        << "<text x=\"" << fmt(x0 + plot_w / 2) << "\" y=\"" << y0 - 12 << "\" text-anchor=\"middle\" font-size=\"14\">"
        << esc(p.title) << "</text>\n"
        << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << fmt(plot_w) << "\" height=\"" << kPlotH
        << "\" fill=\"none\" stroke=\"black\"/>\n";
    for (int k = 0; k <= static_cast<int>(axis.hi - axis.lo); ++k) {
      const double v = std::pow(10.0, axis.lo + k);
      const double y = py(v);
      out << "<line x1=\"" << x0 - 5 << "\" y1=\"" << fmt(y) << "\" x2=\"" << fmt(x0 + plot_w) << "\" y2=\"" << fmt(y)
          << "\" stroke=\"#dddddd\"/>\n"
          << "<text x=\"" << x0 - 8 << "\" y=\"" << fmt(y + 4) << "\" text-anchor=\"end\">" << svg::decade_label(v)
          << "</text>\n";
    }
    out << "<text transform=\"translate(" << x0 - 58 << "," << y0 + kPlotH / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
        << esc(p.y_label) << "</text>\n";
    for (std::size_t g = 0; g < scenarios.size(); ++g) {
      const double gx = x0 + (plot_w - group_w * static_cast<double>(scenarios.size())) / 2 + group_w * static_cast<double>(g);
      out << "<text x=\"" << fmt(gx + group_w / 2) << "\" y=\"" << y0 + kPlotH + 18 << "\" text-anchor=\"middle\">"
          << esc(scenarios[g]) << "</text>\n";
      for (const auto& r : rows) {
        if (text(r, "scenario") != scenarios[g]) continue;
        const std::string se = series_name(r);
        const auto si = static_cast<double>(std::find(series.begin(), series.end(), se) - series.begin());
        const std::string pl = text(r, "planner");
        const int pidx = static_cast<int>(std::find(planners.begin(), planners.end(), pl) - planners.begin());
        const char* colour = svg::planner_colour(pl, pidx);
        const double x = gx + (group_w - static_cast<double>(series.size()) * kSlot) / 2 + (si + 0.5) * kSlot;
        const double m = number(r, p.key) * p.scale;
        const double rate = number(r, "success_rate");
        out << "<g class=\"series\" data-scenario=\"" << esc(scenarios[g]) << "\" data-planner=\"" << esc(se) << "\">";
        if (p.whisker) {
          const double w = number(r, p.whisker) * p.scale;
          if (std::isfinite(w) && w > 0 && std::isfinite(m) && m > 0) {
            out << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(py(m)) << "\" x2=\"" << fmt(x) << "\" y2=\"" << fmt(py(w))
                << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>"
                << "<line x1=\"" << fmt(x - 5) << "\" y1=\"" << fmt(py(w)) << "\" x2=\"" << fmt(x + 5) << "\" y2=\""
                << fmt(py(w)) << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>";
          }
        }
        if (std::isfinite(m) && m > 0) {
          out << "<rect x=\"" << fmt(x - 6) << "\" y=\"" << fmt(py(m)) << "\" width=\"12\" height=\""
              << fmt(y0 + kPlotH - py(m)) << "\" fill=\"" << colour << "\" fill-opacity=\"0.35\" stroke=\"" << colour
              << "\"/><circle cx=\"" << fmt(x) << "\" cy=\"" << fmt(py(m)) << "\" r=\"3.5\" fill=\"" << colour << "\"/>";
        }
        out << "<title>" << esc(scenarios[g] + ", " + se) << "</title></g>\n";
        if (pi == 0 && std::isfinite(rate)) {
          char b[32];
          std::snprintf(b, sizeof b, "%.0f%%", 100 * rate);
          out << "<text x=\"" << fmt(x) << "\" y=\"" << y0 + kPlotH + 34 << "\" text-anchor=\"middle\" font-size=\"9\">"
              << b << "</text>\n";
        }
      }
    }
    out << "</g>\n";
  }
  // Legend: one entry per series, four to a row.
  out << "<g class=\"legend\">\n<text x=\"" << kLeft << "\" y=\"" << kTop + kPlotH + 56
      << "\" font-size=\"11\">percentages under the time panel: runs solved</text>\n";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const double lx = kLeft + static_cast<double>(i % 4) * 220, ly = kTop + kPlotH + 76 + 20 * static_cast<double>(i / 4);
    std::string planner = series[i].substr(0, series[i].find(" ("));
    const int pidx = static_cast<int>(std::find(planners.begin(), planners.end(), planner) - planners.begin());
    out << "<rect x=\"" << lx << "\" y=\"" << ly - 9 << "\" width=\"12\" height=\"12\" fill=\""
        << svg::planner_colour(planner, pidx) << "\"/>\n"
        << "<text x=\"" << lx + 18 << "\" y=\"" << ly + 2 << "\">" << esc(series[i]) << "</text>\n";
  }
  out << "</g>\n";
  svg::end(out);
}

void write_bench_svg_file(const nlohmann::json& rows, const std::string& title, const std::string& file) {
  std::ofstream f(file);
  if (!f) throw LoadError(file + ": cannot write the plot");
  write_bench_svg(rows, title, f);
  if (!f.flush()) throw LoadError(file + ": cannot write the plot");
}

}  // namespace handplan::io
