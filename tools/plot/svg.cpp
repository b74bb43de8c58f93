#include "svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace handplan::svg {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string decade_label(double v) {
  char b[64];
  if (v >= 1) {
    std::snprintf(b, sizeof b, "%.0f", v);
  } else {
    std::snprintf(b, sizeof b, "%g", v);
  }
  return b;
}

std::string linear_label(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

const char* planner_colour(const std::string& planner, int index) {
  static const std::map<std::string, const char*> known{
      {"pmd", "#1f77b4"}, {"pmd-connect", "#9467bd"}, {"prm", "#d62728"}, {"rrtc", "#2ca02c"}};
  static const char* const others[] = {"#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  const auto it = known.find(planner);
  return it != known.end() ? it->second : others[index % 6];
}

LogAxis log_axis(const std::vector<double>& values) {
  double mn = std::numeric_limits<double>::infinity(), mx = -std::numeric_limits<double>::infinity();
  for (double v : values) {
    if (std::isfinite(v) && v > 0) {
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
  }
  if (!std::isfinite(mn)) mn = mx = 1.0;
  LogAxis a{std::floor(std::log10(mn)), std::ceil(std::log10(mx))};
  if (a.hi <= a.lo) a.hi = a.lo + 1;
  return a;
}

void begin(std::ostream& out, double width, double height, const std::string& title) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << width << "\" height=\"" << height << "\" fill=\"white\"/>\n"
      << "<text x=\"" << width / 2 << "\" y=\"26\" text-anchor=\"middle\" font-size=\"16\">" << esc(title) << "</text>\n";
}

void end(std::ostream& out) { out << "</svg>\n"; }

}  // namespace handplan::svg
