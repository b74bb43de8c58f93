// Hand-written SVG 1.1 for the plots (the scaling study's, the benchmark
// tables'): text escaping, coordinates, tick labels, each planner's colour,
// log axes over decades. No plotting library: a plot is a few dozen elements.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace handplan::svg {

// Text and attribute values: & < > " escaped.
std::string esc(const std::string& s);
// Coordinates to 0.1 px.
std::string fmt(double v);
// Tick labels: decades as 1, 10, 1000, 0.1; linear ticks to two places.
std::string decade_label(double v);
std::string linear_label(double v);
// The planners' colours: handplan's own fixed, others from a palette by index.
const char* planner_colour(const std::string& planner, int index);

// A log10 axis: whole decades around the positive finite values (one decade
// around 1 when there are none).
struct LogAxis {
  double lo = 0.0;  // log10 of the lowest tick
  double hi = 1.0;  // log10 of the highest
};
LogAxis log_axis(const std::vector<double>& values);

// <?xml ...?><svg ...> with a white background and a centred title; end() closes it.
void begin(std::ostream& out, double width, double height, const std::string& title);
void end(std::ostream& out);

}  // namespace handplan::svg
