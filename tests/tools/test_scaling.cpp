// handplan-scaling with tiny settings: it exits 0, writes the CSV with the
// documented columns and one row per (arm, obstacle count, planner), and an
// SVG that is one well-formed document with one polyline per planner and arm
// in each of its three panels. (No timing is asserted: tests do not time.)
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "scaling_study.hpp"
#include "test_support.hpp"

namespace test = handplan::test;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

#ifdef HANDPLAN_SCALING  // tests/CMakeLists.txt defines it
TEST_CASE("handplan-scaling: CSV columns and rows, a well-formed SVG with one polyline per planner and arm per panel") {
  const std::string dir = test::scratch_path("scaling_test");
  const test::CommandResult run = test::run_command(std::string(HANDPLAN_SCALING) +
                                                    " --runs 1 --counts 1,3 --planners pmd,rrtc --max-checks 4000 --out " + dir);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);

  // scaling.csv: the header is the documented column list; 2 arms x 2 counts x 2 planners rows.
  std::ifstream csv(dir + "/scaling.csv");
  std::string line;
  REQUIRE(std::getline(csv, line));
  const auto cols = split(line, ',');
  CHECK(cols == handplan::scaling::csv_columns());
  for (const char* needed : {"arm", "obstacles", "planner", "success_rate", "median_time_us", "median_checks"}) {
    CHECK(std::find(cols.begin(), cols.end(), needed) != cols.end());
  }
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    if (!line.empty()) rows.push_back(split(line, ','));
  }
  REQUIRE(rows.size() == 8);
  int tx90 = 0;
  for (const auto& r : rows) {
    REQUIRE(r.size() == cols.size());
    CHECK((r[0] == "sah_arm3" || r[0] == "sah_tx90"));
    CHECK((r[2] == "1" || r[2] == "3"));
    CHECK((r[3] == "pmd" || r[3] == "rrtc"));
    const double rate = std::stod(r[6]);
    CHECK(rate >= 0.0);
    CHECK(rate <= 1.0);
    CHECK(std::stod(r[9]) > 0.0);  // some checks were made
    tx90 += r[0] == "sah_tx90" && r[1] == "6" ? 1 : 0;
  }
  CHECK(tx90 == 4);
  // runs.csv: one row per run.
  std::ifstream runs(dir + "/runs.csv");
  int run_rows = -1;
  while (std::getline(runs, line)) run_rows += line.empty() ? 0 : 1;
  CHECK(run_rows == 8);

  // scaling.svg: one <svg ...> ... </svg> document, 3 panels x (2 planners x 2 arms) polylines.
  const std::string svg = slurp(dir + "/scaling.svg");
  CHECK(count_of(svg, "<svg ") == 1);
  CHECK(count_of(svg, "</svg>") == 1);
  CHECK(svg.find("<svg ") < svg.find("</svg>"));
  CHECK(svg.find_first_not_of(" \n\r\t", svg.find("</svg>") + 6) == std::string::npos);
  CHECK(count_of(svg, "<g class=\"panel\">") == 3);
  CHECK(count_of(svg, "<polyline ") == 3 * 4);
  for (const char* planner : {"pmd", "rrtc"}) {
    CHECK(count_of(svg, std::string("<polyline class=\"series\" data-planner=\"") + planner + "\"") == 3 * 2);
  }
  // Every element that opens closes: <g> groups balance, every polyline is self-closed.
  CHECK(count_of(svg, "<g ") == count_of(svg, "</g>"));
  int self_closed = 0;
  for (std::size_t at = svg.find("<polyline "); at != std::string::npos; at = svg.find("<polyline ", at + 1)) {
    const std::size_t end = svg.find('>', at);
    if (end != std::string::npos && svg[end - 1] == '/') ++self_closed;
  }
  CHECK(self_closed == 12);
}
#endif

TEST_CASE("write_svg: a series with no plottable point still gets its (empty) polyline, text is escaped") {
  handplan::scaling::ScalingRow r;
  r.arm = "a<b";
  r.planner = "p&q";
  r.obstacles = 2;
  r.runs = 1;
  r.median_time_us = 0.0;  // not on a log axis
  r.median_checks = 10.0;
  r.success_rate = 0.0;
  std::ostringstream out;
  handplan::scaling::write_svg({r}, "t & t", out);
  const std::string svg = out.str();
  CHECK(count_of(svg, "<polyline ") == 3);
  CHECK(svg.find("p&amp;q / a&lt;b") != std::string::npos);
  CHECK(svg.find("t &amp; t") != std::string::npos);
  CHECK(svg.find("p&q") == std::string::npos);
}
