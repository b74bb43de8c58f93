// handplan-ompl-bench (tools/ompl_bench/): one cheap run (scenario 1, one
// seed, a 1 s OMPL time limit) prints a row per planner with `handplan bench
// --json`'s keys, exits 0, and writes its CSV and an OMPL benchmark log of the
// layout ompl_benchmark_statistics.py reads. Compiled in only where the
// program is built (libompl-dev found): tests/CMakeLists.txt defines
// HANDPLAN_OMPL_BENCH then.
#include <doctest/doctest.h>

#ifdef HANDPLAN_OMPL_BENCH

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "command.hpp"
#include "test_support.hpp"

namespace test = handplan::test;

namespace {

using Run = test::CommandResult;
Run run(const std::string& cmd) { return test::run_command(cmd); }

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

}  // namespace

TEST_CASE("handplan-ompl-bench --json: all 9 planners on scenario 1, bench's keys, exit 0, log and CSV") {
  const std::string scenario = test::source_dir() + "/config/scenarios/iros09-scenario1.json";
  const std::string log = test::scratch_path("ompl_bench_test.log");
  const std::string csv = test::scratch_path("ompl_bench_test.csv");
  std::remove(log.c_str());
  std::remove(csv.c_str());
  const Run r = run(std::string(HANDPLAN_OMPL_BENCH) + " " + scenario + " --runs 1 --time-limit 1 --json --log " +
                    log + " --csv " + csv);
  REQUIRE(r.exit_code == 0);
  const auto rows = nlohmann::json::parse(r.out);
  REQUIRE(rows.is_array());

  // The keys of `handplan bench --json`'s rows, from the command itself.
  const Run bench = run(std::string(HANDPLAN_CLI) + " bench " + scenario + " --planners pmd --runs 1 --json");
  REQUIRE(bench.exit_code == 0);
  const auto bench_rows = nlohmann::json::parse(bench.out);
  REQUIRE(bench_rows.size() == 1);
  std::set<std::string> bench_keys;
  for (const auto& item : bench_rows[0].items()) bench_keys.insert(item.key());
  REQUIRE(bench_keys.count("naturalness_mean") == 1);

  const std::vector<std::string> planners{"pmd",          "pmd-connect",     "prm",
                                          "rrtc",         "ompl-prm",        "ompl-lazyprm",
                                          "ompl-rrtconnect", "ompl-rrtconnect-batched", "ompl-kpiece"};
  REQUIRE(rows.size() == planners.size());
  for (std::size_t i = 0; i < planners.size(); ++i) {
    const auto& row = rows[i];
    CAPTURE(row.dump());
    CHECK(row["planner"] == planners[i]);
    CHECK(row["scenario"] == "iros09-scenario1");
    CHECK(row["runs"] == 1);
    for (const auto& key : bench_keys) CHECK_MESSAGE(row.contains(key), key);
    for (const char* key : {"pmd_time_ratio", "pmd_checks_ratio", "median_cpu_us"}) CHECK(row.contains(key));
    const double rate = row["success_rate"].get<double>();
    CHECK((rate == 0.0 || rate == 1.0));
    CHECK(row["median_us"].get<double>() > 0.0);
    CHECK(row["median_checks"].get<double>() > 0.0);  // every planner checks start and goal at least
    if (rate == 1.0) CHECK(row["naturalness_max"].get<double>() >= row["naturalness_mean"].get<double>());
  }
  CHECK(rows[0]["pmd_time_ratio"].get<double>() == doctest::Approx(1.0));

  // The CSV: a header and one line per run.
  const std::vector<std::string> csv_lines = lines_of(csv);
  CHECK(csv_lines.size() == 1 + planners.size());
  // handplan's CPU time spans plan() alone, as its wall time does (the
  // planner's init, which builds the collision world, is outside both), so
  // for its single-threaded planners it exceeds the wall time by no more than
  // the clocks' reads (50 us of slack for a VM's accounting).
  auto split_csv = [](const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    for (const char c : line) {
      if (c == ',') {
        out.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    out.push_back(cell);
    return out;
  };
  REQUIRE(!csv_lines.empty());
  const std::vector<std::string> header = split_csv(csv_lines[0]);
  REQUIRE(header.size() >= 7);
  REQUIRE(header[1] == "planner");
  REQUIRE(header[5] == "time_us");
  REQUIRE(header[6] == "cpu_us");
  int handplan_runs = 0;
  for (std::size_t k = 1; k < csv_lines.size(); ++k) {
    const std::vector<std::string> f = split_csv(csv_lines[k]);
    REQUIRE(f.size() >= 7);
    if (starts_with(f[1], "ompl-")) continue;
    CAPTURE(csv_lines[k]);
    CHECK(std::stod(f[6]) <= std::stod(f[5]) + 50.0);
    ++handplan_runs;
  }
  CHECK(handplan_runs == 4);

  // The log: OMPL's header lines, then per planner its name, common
  // properties, run properties and "1 runs", each block closed by ".".
  const std::vector<std::string> lines = lines_of(log);
  REQUIRE(lines.size() > 20);
  CHECK(starts_with(lines[0], "OMPL version "));
  CHECK(lines[1] == "Experiment iros09-scenario1");
  CHECK(starts_with(lines[2], "Running on "));
  CHECK(starts_with(lines[3], "Starting at "));
  CHECK(lines[4] == "<<<|");
  std::size_t i = 5;
  while (i < lines.size() && lines[i] != "|>>>") ++i;
  ++i;
  REQUIRE(i < lines.size());
  if (lines[i] == "<<<|") {  // the optional CPU block
    while (i < lines.size() && lines[i] != "|>>>") ++i;
    ++i;
  }
  REQUIRE(i + 8 < lines.size());
  CHECK(lines[i++] == "1 is the random seed");
  CHECK(lines[i++] == "1 seconds per run");
  CHECK(starts_with(lines[i++], "0 MB per run"));
  CHECK(lines[i++] == "1 runs per planner");
  CHECK(lines[i++].find("seconds spent to collect the data") != std::string::npos);
  CHECK(lines[i++] == "1 enum type");
  CHECK(starts_with(lines[i++], "status|"));
  REQUIRE(lines[i++] == "9 planners");
  for (const auto& planner : planners) {
    REQUIRE(i < lines.size());
    CHECK(lines[i++] == planner);
    const int common = std::stoi(lines[i++]);
    i += static_cast<std::size_t>(common);
    const int properties = std::stoi(lines[i++]);
    i += static_cast<std::size_t>(properties);
    REQUIRE(i + 2 < lines.size());
    CHECK(lines[i++] == "1 runs");
    // One value per property, each followed by "; ".
    const std::string& values = lines[i++];
    std::size_t fields = 0;
    for (std::size_t at = values.find("; "); at != std::string::npos; at = values.find("; ", at + 2)) ++fields;
    CHECK(fields == static_cast<std::size_t>(properties));
    CHECK(lines[i++] == ".");
  }
}

#endif  // HANDPLAN_OMPL_BENCH
