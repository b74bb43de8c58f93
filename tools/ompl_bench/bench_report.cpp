#include "bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "run_planner.hpp"

namespace handplan::ompl_bench {
namespace {

bool is_handplan(const std::string& planner) { return io::known_planner(planner); }

std::ofstream open_out(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  return out;
}

// A number for the CSV and the log: empty when not finite (the log's reader
// takes an empty field as NULL).
std::string field(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

double ratio(double a, double b) { return std::isfinite(a) && std::isfinite(b) && b > 0.0 ? a / b : kNaN; }

double row_number(const nlohmann::json& row, const char* key) {
  return row.contains(key) ? number_or_nan(row.at(key)) : kNaN;
}

}  // namespace

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json summary_rows(const ScenarioRuns& scenario) {
  nlohmann::json rows = nlohmann::json::array();
  double pmd_time = kNaN, pmd_cpu = kNaN, pmd_checks = kNaN;
  for (const PlannerRuns& p : scenario.planners) {
    std::vector<double> times, cpu, thread_cpu, nodes, checks, lengths, dims;
    double natural_sum = 0.0, natural_max = 0.0, radius_sum = 0.0;
    int solved = 0;
    int capacity_runs = 0;  // handplan's runs that filled a buffer (OMPL's have no such end)
    for (const RunRecord& r : p.runs) {
      if (r.status == "capacity_exhausted") ++capacity_runs;
      times.push_back(r.time_us);
      cpu.push_back(r.cpu_us);
      thread_cpu.push_back(r.main_cpu_us);
      nodes.push_back(r.nodes);
      checks.push_back(static_cast<double>(r.checks));
      if (!r.solved) continue;
      lengths.push_back(r.path_length);
      if (std::isfinite(r.dimension)) dims.push_back(r.dimension);
      natural_sum += r.naturalness_mean;
      radius_sum += r.pmd_radius_mean;
      natural_max = solved == 0 ? r.naturalness_max : std::max(natural_max, r.naturalness_max);
      ++solved;
    }
    const int runs = static_cast<int>(p.runs.size());
    const double median_time = quantile(times, 0.5);
    const double median_checks = quantile(checks, 0.5);
    const double median_cpu = quantile(cpu, 0.5);
    if (p.planner == "pmd") {
      pmd_time = median_time;
      pmd_cpu = median_cpu;
      pmd_checks = median_checks;
    }
    nlohmann::json row = {
        {"scenario", scenario.scenario},
        {"planner", p.planner},
        {"mode", is_handplan(p.planner) ? nlohmann::json("lazy") : nlohmann::json(nullptr)},
        {"runs", runs},
        {"success_rate", runs > 0 ? static_cast<double>(solved) / runs : 0.0},
        {"median_us", number_or_null(median_time)},
        {"p95_us", number_or_null(quantile(times, 0.95))},
        {"median_nodes", number_or_null(quantile(nodes, 0.5))},
        {"median_checks", number_or_null(median_checks)},
        {"median_path_length", number_or_null(quantile(lengths, 0.5))},
        {"median_dimension", number_or_null(io::reports_dimension(p.planner) ? quantile(dims, 0.5) : kNaN)},
        {"naturalness_mean", solved > 0 ? nlohmann::json(natural_sum / solved) : nlohmann::json(nullptr)},
        {"naturalness_max", solved > 0 ? nlohmann::json(natural_max) : nlohmann::json(nullptr)},
        {"pmd_radius_mean", solved > 0 ? nlohmann::json(radius_sum / solved) : nlohmann::json(nullptr)},
        {"straight_naturalness_mean", number_or_null(scenario.straight_naturalness_mean)},
        {"straight_pmd_radius_mean", number_or_null(scenario.straight_pmd_radius_mean)},
        {"capacity_exhausted_runs", capacity_runs},
        {"median_cpu_us", number_or_null(median_cpu)},
        {"median_thread_cpu_us", number_or_null(quantile(thread_cpu, 0.5))},
    };
    rows.push_back(row);
  }
  for (auto& row : rows) {
    row["pmd_time_ratio"] = number_or_null(ratio(pmd_time, row_number(row, "median_us")));
    row["pmd_cpu_ratio"] = number_or_null(ratio(pmd_cpu, row_number(row, "median_cpu_us")));
    row["pmd_checks_ratio"] = number_or_null(ratio(pmd_checks, row_number(row, "median_checks")));
  }
  return rows;
}

void print_table(std::ostream& out, const nlohmann::json& rows, bool header) {
  const auto num = [&out](double v, int width, int precision) {
    out << std::setw(width);
    if (std::isfinite(v)) {
      out << std::fixed << std::setprecision(precision) << v;
    } else {
      out << "-";
    }
  };
  if (header) {
    out << std::left << std::setw(18) << "scenario" << std::setw(25) << "planner" << std::right << std::setw(5) << "runs"
        << std::setw(8) << "success" << std::setw(11) << "median ms" << std::setw(10) << "p95 ms" << std::setw(9)
        << "cpu ms" << std::setw(9) << "checks" << std::setw(8) << "nodes" << std::setw(8) << "length" << std::setw(9)
        << "nat mean" << std::setw(8) << "nat max" << std::setw(12) << "pmd/x time" << std::setw(11) << "pmd/x cpu" << std::setw(14) << "pmd/x checks"
        << "\n";
  }
  for (const auto& row : rows) {
    out << std::left << std::setw(18) << row.at("scenario").get<std::string>() << std::setw(25)
        << row.at("planner").get<std::string>() << std::right << std::setw(5) << row.at("runs").get<int>();
    num(row_number(row, "success_rate"), 8, 2);
    num(row_number(row, "median_us") / 1000.0, 11, 2);
    num(row_number(row, "p95_us") / 1000.0, 10, 2);
    num(row_number(row, "median_cpu_us") / 1000.0, 9, 2);
    num(row_number(row, "median_checks"), 9, 0);
    num(row_number(row, "median_nodes"), 8, 0);
    num(row_number(row, "median_path_length"), 8, 3);
    num(row_number(row, "naturalness_mean"), 9, 3);
    num(row_number(row, "naturalness_max"), 8, 3);
    num(row_number(row, "pmd_time_ratio"), 12, 3);
    num(row_number(row, "pmd_cpu_ratio"), 11, 3);
    num(row_number(row, "pmd_checks_ratio"), 14, 3);
    out << "\n";
  }
}

void write_csv(const std::string& path, const std::vector<ScenarioRuns>& all) {
  std::ofstream out = open_out(path);
  out << "scenario,planner,seed,solved,status,time_us,cpu_us,thread_cpu_us,setup_us,simplify_us,checks,nodes,"
         "path_length,dimension,naturalness_mean,naturalness_max,error\n";
  for (const ScenarioRuns& s : all) {
    for (const PlannerRuns& p : s.planners) {
      for (const RunRecord& r : p.runs) {
        std::string error = r.error;
        std::replace(error.begin(), error.end(), '"', '\'');
        out << s.scenario << "," << r.planner << "," << r.seed << "," << (r.solved ? 1 : 0) << ",\"" << r.status
            << "\"," << field(r.time_us) << "," << field(r.cpu_us) << "," << field(r.main_cpu_us) << ","
            << field(r.setup_us) << "," << field(r.simplify_us) << "," << r.checks << "," << field(r.nodes) << ","
            << field(r.path_length) << "," << field(r.dimension) << "," << field(r.naturalness_mean) << ","
            << field(r.naturalness_max) << ",\"" << error << "\"\n";
      }
    }
  }
}

void write_benchmark_log(const std::string& path, const ScenarioRuns& scenario, const LogMeta& meta) {
  std::ofstream out = open_out(path);
  out << "OMPL version " << meta.ompl_version << "\n";
  out << "Experiment " << scenario.scenario << "\n";
  out << "Running on " << (meta.host.empty() ? "UNKNOWN" : meta.host) << "\n";
  out << "Starting at " << meta.start_time << "\n";
  out << "<<<|\n" << meta.setup << (meta.setup.empty() || meta.setup.back() == '\n' ? "" : "\n") << "|>>>\n";
  out << "<<<|\n" << meta.cpu_info << (meta.cpu_info.empty() || meta.cpu_info.back() == '\n' ? "" : "\n") << "|>>>\n";
  out << meta.first_seed << " is the random seed\n";
  out << meta.time_limit_s << " seconds per run\n";
  out << meta.memory_limit_mb << " MB per run\n";
  out << meta.runs << " runs per planner\n";
  out << meta.total_s << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const auto& name : meta.status_names) out << "|" << name;
  out << "\n";
  out << scenario.planners.size() << " planners\n";
  static const char* const properties[] = {
      "time REAL",          "solved BOOLEAN",     "status ENUM",          "solution length REAL",
      "collision checks INTEGER", "graph states INTEGER", "cpu time REAL", "thread cpu time REAL",
      "setup time REAL",    "simplification time REAL", "naturalness mean REAL", "naturalness max REAL",
      "dimension INTEGER",  "seed INTEGER"};
  for (const PlannerRuns& p : scenario.planners) {
    out << p.planner << "\n";
    // The common properties: the settings the (first) run reported.
    const std::map<std::string, std::string> common = p.runs.empty() ? std::map<std::string, std::string>{} : p.runs.front().settings;
    out << common.size() << " common properties\n";
    for (const auto& [key, value] : common) out << key << " = " << value << "\n";
    out << std::size(properties) << " properties for each run\n";
    for (const char* prop : properties) out << prop << "\n";
    out << p.runs.size() << " runs\n";
    for (const RunRecord& r : p.runs) {
      const std::string values[] = {field(r.time_us * 1e-6),
                                    r.solved ? "1" : "0",
                                    std::to_string(r.status_enum),
                                    r.solved ? field(r.path_length) : "",
                                    std::to_string(r.checks),
                                    field(r.nodes),
                                    field(r.cpu_us * 1e-6),
                                    field(r.main_cpu_us * 1e-6),
                                    field(r.setup_us * 1e-6),
                                    field(r.simplify_us * 1e-6),
                                    r.solved ? field(r.naturalness_mean) : "",
                                    r.solved ? field(r.naturalness_max) : "",
                                    field(r.dimension),
                                    std::to_string(r.seed)};
      for (const auto& v : values) out << v << "; ";
      out << "\n";
    }
    out << ".\n";
  }
}

}  // namespace handplan::ompl_bench
