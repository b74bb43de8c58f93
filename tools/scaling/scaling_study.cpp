#include "scaling_study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <sys/stat.h>

#include "clutter.hpp"
#include "run_planner.hpp"

namespace handplan::scaling {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void make_dir(const std::string& d) { ::mkdir(d.c_str(), 0755); }

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from <= s.size()) {
    const std::size_t comma = std::min(s.find(',', from), s.size());
    if (comma > from) out.push_back(s.substr(from, comma - from));
    from = comma + 1;
  }
  return out;
}

}  // namespace

std::vector<ArmCase> default_arms(const std::string& config_dir) {
  return {{"sah_arm3", config_dir + "/scenarios/iros09-scenario1.json"},
          {"sah_tx90", config_dir + "/scenarios/tx90-scenario1.json"}};
}

std::vector<ScalingRow> run_scaling(const ScalingOptions& opt, std::vector<RunRecord>& runs, std::ostream& log) {
  std::vector<ScalingRow> rows;
  const int most = *std::max_element(opt.counts.begin(), opt.counts.end());
  const std::vector<std::string> keep = split(opt.keep);
  if (*std::min_element(opt.counts.begin(), opt.counts.end()) < static_cast<int>(keep.size())) {
    throw io::LoadError("--counts: every count must hold the " + std::to_string(keep.size()) + " kept base obstacle(s)");
  }
  make_dir(opt.out_dir);
  make_dir(opt.out_dir + "/scenes");
  for (const ArmCase& arm : opt.arms) {
    // One draw of the most items; each scene takes its first ones.
    scenes::ClutterOptions c;
    c.seed = opt.clutter_seed;
    c.count = most - static_cast<int>(keep.size());
    c.keep_all = false;
    c.keep = keep;
    const scenes::ClutterResult clutter = scenes::make_clutter(arm.base, c);
    for (const int n : opt.counts) {
      nlohmann::ordered_json j = clutter.scenario;
      nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
      for (int i = 0; i < n; ++i) obstacles.push_back(clutter.scenario["obstacles"][static_cast<std::size_t>(i)]);
      j["obstacles"] = obstacles;
      j["name"] = "scaling-" + arm.robot + "-" + std::to_string(n);
      j["description"] = "Scaling study scene: the base's " + opt.keep + " and the first " +
                         std::to_string(n - static_cast<int>(keep.size())) + " items of make_clutter seed " +
                         std::to_string(opt.clutter_seed) + " around the grasp target.";
      // The scene lives beside its base so that a relative robot reference still resolves.
      const std::string path = opt.out_dir + "/scenes/" + arm.robot + "-" + std::to_string(n) + ".json";
      if (j["robot"].get<std::string>().find('/') != std::string::npos) {
        throw io::LoadError(arm.base + ": the study needs a robot given by name");
      }
      std::ofstream(path) << j.dump(2) << "\n";
      const io::ScenarioFile s = io::load_scenario(path);
      for (const auto& planner : opt.planners) {
        if (!io::known_planner(planner)) throw io::LoadError("--planners: unknown planner '" + planner + "'");
        std::vector<double> times, checks, nodes, lengths;
        int solved = 0;
        for (int seed = 1; seed <= opt.runs; ++seed) {
          PlannerParams p = s.params;
          p.seed = static_cast<std::uint64_t>(seed);
          p.max_checks = opt.max_checks;
          const io::PlanRun& run = io::run_planner(s, planner, p);
          const PlanResult& r = run.result;
          // Capacity (a full roadmap) ends a run like the check budget: not solved.
          if (is_error(r.status) && r.status != Status::CapacityExhausted) {
            throw io::LoadError(path + ": " + io::explain_status(s, run));
          }
          RunRecord rec{arm.robot, s.robot->arm_dofs, n, planner, seed, r.solved, status_name(r.status),
                        run.time_us, r.collision_checks, r.nodes, r.solved ? r.path_length : std::nan("")};
          runs.push_back(rec);
          times.push_back(run.time_us);
          checks.push_back(static_cast<double>(r.collision_checks));
          nodes.push_back(r.nodes);
          if (r.solved) {
            ++solved;
            lengths.push_back(r.path_length);
          }
        }
        ScalingRow row;
        row.arm = arm.robot;
        row.arm_dofs = s.robot->arm_dofs;
        row.obstacles = n;
        row.planner = planner;
        row.runs = opt.runs;
        row.solved = solved;
        row.success_rate = static_cast<double>(solved) / opt.runs;
        row.median_time_us = quantile(times, 0.5);
        row.p95_time_us = quantile(times, 0.95);
        row.median_checks = quantile(checks, 0.5);
        row.median_nodes = quantile(nodes, 0.5);
        row.median_path_length = quantile(lengths, 0.5);
        rows.push_back(row);
        log << std::left << std::setw(9) << arm.robot << std::right << std::setw(4) << n << " obstacles  "
            << std::left << std::setw(5) << planner << std::right << " solved " << solved << "/" << opt.runs
            << "  median " << std::fixed << std::setprecision(1) << row.median_time_us / 1000.0 << " ms, "
            << std::setprecision(0) << row.median_checks << " checks\n"
            << std::flush;
      }
    }
  }
  return rows;
}

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> c{"arm",           "arm_dofs",       "obstacles",   "planner",
                                          "runs",          "solved",         "success_rate", "median_time_us",
                                          "p95_time_us",   "median_checks",  "median_nodes", "median_path_length"};
  return c;
}

const std::vector<std::string>& run_csv_columns() {
  static const std::vector<std::string> c{"arm",  "arm_dofs", "obstacles", "planner", "seed",       "solved",
                                          "status", "time_us", "checks",    "nodes",   "path_length"};
  return c;
}

namespace {
void header(const std::vector<std::string>& cols, std::ostream& out) {
  for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << "\n";
}
std::string num(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}
}  // namespace

void write_csv(const std::vector<ScalingRow>& rows, std::ostream& out) {
  header(csv_columns(), out);
  for (const auto& r : rows) {
    out << r.arm << "," << r.arm_dofs << "," << r.obstacles << "," << r.planner << "," << r.runs << "," << r.solved
        << "," << num(r.success_rate) << "," << num(r.median_time_us) << "," << num(r.p95_time_us) << ","
        << num(r.median_checks) << "," << num(r.median_nodes) << "," << num(r.median_path_length) << "\n";
  }
}

void write_runs_csv(const std::vector<RunRecord>& runs, std::ostream& out) {
  header(run_csv_columns(), out);
  for (const auto& r : runs) {
    out << r.arm << "," << r.arm_dofs << "," << r.obstacles << "," << r.planner << "," << r.seed << ","
        << (r.solved ? 1 : 0) << "," << r.status << "," << num(r.time_us) << "," << r.checks << "," << r.nodes << ","
        << num(r.path_length) << "\n";
  }
}

}  // namespace handplan::scaling
