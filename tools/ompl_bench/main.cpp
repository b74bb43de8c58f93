// handplan-ompl-bench SCENARIO... [--runs N] [--seed S] [--json] [--log FILE] [--csv FILE]
//                    [--time-limit SECONDS] [--planners a,b,...] [--checker batched|reference]
//                    [--plot FILE.svg] [--view-run FILE.html] [--paths DIR]
// handplan's planners (pmd, pmd-connect, prm, rrtc: in this process, exactly
// as `handplan bench` runs them) and OMPL's PRM, LazyPRM, RRTConnect and KPIECE1 (each
// (planner, seed) in a child process of its own) on the same scenarios, seeds
// and collision checker. Prints per (scenario, planner) the success rate,
// median and p95 wall time, CPU time, collision checks, path length,
// naturalness and the ratios handplan-PMD / planner; writes a CSV of every
// run and an OMPL benchmark log per scenario. Method: docs/BENCHMARKS.md.
// Exit codes: 0 it ran (whatever the success rates), 2 bad input.
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_plot.hpp"
#include "bench_report.hpp"
#include "child_process.hpp"
#include "naturalness.hpp"
#include "ompl_query.hpp"
#include "result_io.hpp"
#include "run_planner.hpp"
#include "view_page.hpp"

namespace hp = handplan;
namespace ob = handplan::ompl_bench;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

struct Options {
  std::vector<std::string> scenarios;
  // handplan's planners (run_planner.hpp), then OMPL's.
  std::vector<std::string> planners = [] {
    std::vector<std::string> all = hp::io::planner_name_list();
    for (const std::string& p : ob::ompl_planner_names()) all.push_back(p);
    return all;
  }();
  std::string checker = "batched";  // planner.checker for every run (both kinds in one process: run twice)
  int runs = 20;
  std::uint64_t seed = 1;
  bool json = false;
  std::string log = "handplan-ompl-bench.log";
  std::string csv = "handplan-ompl-bench.csv";
  double time_limit_s = 10.0;
  std::string plot;      // SVG of the summary table
  std::string view_run;  // the viewer's page of the first run of handplan's first planner
  std::string three_dir;
  std::string paths;  // non-empty: every solved run's path as DIR/<scenario>-<planner>-<seed>.json
};

std::string stem(const std::string& path) {
  std::string base = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  if (base.size() > 5 && base.compare(base.size() - 5, 5, ".json") == 0) base.resize(base.size() - 5);
  return base;
}

// FILE for one scenario; with several, FILE's name gets "-<scenario>" before its extension.
std::string log_path(const std::string& file, const std::string& scenario, bool several) {
  if (!several) return file;
  const std::size_t slash = file.rfind('/');
  const std::size_t dot = file.rfind('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return has_ext ? file.substr(0, dot) + "-" + scenario + file.substr(dot) : file + "-" + scenario;
}

std::string first_line_with(const std::string& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, prefix.size(), prefix) == 0) return line;
  }
  return "";
}

std::string machine_text() {
  std::string model = first_line_with("/proc/cpuinfo", "model name");
  if (const auto colon = model.find(':'); colon != std::string::npos) model = model.substr(colon + 2);
  std::ifstream loadavg("/proc/loadavg");
  std::string l1, l5, l15;
  loadavg >> l1 >> l5 >> l15;
  std::ostringstream s;
  s << model << ", " << sysconf(_SC_NPROCESSORS_ONLN) << " cores online, load average " << l1 << " " << l5 << " "
    << l15 << " at the start";
  return s.str();
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "UNKNOWN";
  return name;
}

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return s.str();
}

std::string method_text(const Options& opt, const hp::io::ScenarioFile& s) {
  const hp::PlannerParams& p = s.params;
  const int n = s.robot->arm_dofs + s.robot->pmd.dims;
  std::ostringstream m;
  m << "handplan-ompl-bench (docs/BENCHMARKS.md) on " << s.path << "\n"
    << "space: [0,1]^" << n << " planning coordinates (" << s.robot->arm_dofs << " normalized arm joints, "
    << s.robot->pmd.dims << " glove coordinates), handplan::ConfigChecker as the validity checker\n"
    << "edge resolution " << p.edge_resolution << " (OMPL longest valid segment fraction " << p.edge_resolution
    << " / sqrt(" << n << "))\n"
    << "OMPL time limit " << opt.time_limit_s << " s per query; shortcutting: "
    << (p.smoothing ? std::to_string(p.smoothing_attempts) : std::string("0")) << " attempts\n"
    << "collision check: " << opt.checker << " (planner.checker; OMPL's rows: the one-configuration check per "
    << "point, ompl-rrtconnect-batched: handplan's edge check)\n"
    << "handplan planners: lazy edges, the scenario's planner block, seeds " << opt.seed << ".."
    << opt.seed + static_cast<std::uint64_t>(opt.runs) - 1 << "\n";
  return m.str();
}

hp::CheckerKind checker_kind(const std::string& name) {
  return name == "reference" ? hp::CheckerKind::Reference : hp::CheckerKind::Batched;
}

ob::RunRecord run_handplan(const hp::io::ScenarioFile& s, const std::string& planner, std::uint64_t seed,
                           int* exit_code, const std::string& view_file, const std::string& three_dir,
                           hp::CheckerKind checker, const std::string& paths_dir) {
  hp::PlannerParams params = s.params;
  params.checker = checker;
  params.seed = seed;
  params.mode = hp::EdgeMode::Lazy;  // `handplan bench`'s default mode
  // CPU time over plan() alone, the span of the wall time (run_planner's
  // init of the planner, its robot and scene, is outside both, as OMPL's
  // SimpleSetup and validity checker are).
  const hp::io::PlanRun& run = hp::io::run_planner(s, planner, params);
  ob::RunRecord rec;
  rec.planner = planner;
  rec.seed = seed;
  rec.status = hp::status_name(run.result.status);
  if (hp::is_error(run.result.status) && run.result.status != hp::Status::CapacityExhausted) {
    std::cerr << "handplan-ompl-bench: " << s.path << ": " << hp::io::explain_status(s, run) << "\n";
    *exit_code = kExitBadInput;
    return rec;
  }
  if (!view_file.empty()) {
    const hp::view::RunInfo info{planner, "lazy", static_cast<long long>(seed),
                                 hp::io::reports_dimension(planner) ? run.result.dimension : -1, "", false, ""};
    try {
      hp::view::write_page(view_file, hp::view::view_data(hp::view::request_for_run(s, run.result, info)), three_dir);
    } catch (const std::runtime_error& e) {  // ViewError, or LoadError from the limits file
      std::cerr << "handplan-ompl-bench: --view-run: " << e.what() << "\n";
      *exit_code = kExitBadInput;
      return rec;
    }
  }
  rec.solved = run.result.solved;
  rec.status_enum = rec.solved ? ob::ompl_exact_solution_status() : ob::ompl_abort_status();
  rec.time_us = run.time_us;
  rec.cpu_us = run.cpu_us;
  rec.main_cpu_us = rec.cpu_us;  // one thread
  rec.checks = run.result.collision_checks;
  rec.nodes = run.result.nodes;
  if (rec.solved && !paths_dir.empty()) {
    std::ofstream f(paths_dir + "/" + stem(s.path) + "-" + planner + "-" + std::to_string(seed) + ".json");
    f << nlohmann::json{{"scenario", s.name}, {"planner", planner}, {"seed", seed},
                        {"path", hp::io::path_json(s, run.result.path.data(), run.result.path.size())}}
             .dump(1)
      << "\n";
  }
  if (rec.solved) {
    rec.path_length = run.result.path_length;
    if (hp::io::reports_dimension(planner)) rec.dimension = run.result.dimension;
    const hp::io::Naturalness n = hp::io::path_naturalness(*s.robot, run.result.path.data(), run.result.path.size());
    rec.naturalness_mean = n.mean;
    rec.naturalness_max = n.max;
    rec.pmd_radius_mean = n.radius_mean;
  }
  return rec;
}

ob::RunRecord run_ompl(const hp::io::ScenarioFile& s, const std::string& planner, std::uint64_t seed,
                       const Options& opt) {
  ob::OmplSettings settings;
  settings.time_limit_s = opt.time_limit_s;
  if (!opt.paths.empty()) settings.path_file = opt.paths + "/" + stem(s.path) + "-" + planner + "-" + std::to_string(seed) + ".json";
  hp::PlannerParams params = s.params;
  params.checker = checker_kind(opt.checker);
  const auto t0 = std::chrono::steady_clock::now();
  const ob::ChildResult child = ob::run_in_child(
      [&] { return ob::to_json(ob::run_ompl_query(s, params, planner, seed, settings)).dump(); },
      3.0 * opt.time_limit_s + 30.0);
  if (child.ok) return ob::record_from_json(nlohmann::json::parse(child.answer));
  ob::RunRecord rec;
  rec.planner = planner;
  rec.seed = seed;
  rec.status = "Crash";
  rec.status_enum = ob::ompl_crash_status();
  rec.error = child.error;
  rec.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "\nhandplan-ompl-bench: " << planner << " seed " << seed << ": " << child.error << "\n";
  return rec;
}

// The naturalness of the scene's own postures: start, goal and the straight
// line between them (whether free or not), for reading the planners' figures.
void print_reference(std::ostream& out, const hp::io::ScenarioFile& s) {
  auto checker = std::make_unique<hp::ConfigChecker>();
  if (checker->init(s.robot.get(), s.scene.get()) != hp::Status::Ok) return;
  hp::DofVector xs, xg;
  if (checker->space().from_joints(s.start.q, xs) != hp::Status::Ok) return;
  if (checker->space().from_joints(s.goal.q, xg) != hp::Status::Ok) return;
  const hp::io::Naturalness line = hp::io::path_naturalness(*s.robot, std::vector<hp::DofVector>{xs, xg});
  const int a = s.robot->arm_dofs, h = s.robot->pmd.dims;
  out << "  " << stem(s.path) << " reference: distance from the PMD 1-2 plane at the start "
      << hp::io::pmd_plane_distance(s.robot->pmd, xs.segment(a, h)) << ", at the goal "
      << hp::io::pmd_plane_distance(s.robot->pmd, xg.segment(a, h)) << ", straight line mean " << line.mean << "\n";
}

void print_threads(std::ostream& out, const nlohmann::json& rows) {
  for (const auto& row : rows) {
    const std::string planner = row.at("planner").get<std::string>();
    if (!ob::is_ompl_planner(planner)) continue;
    const double wall = ob::number_or_nan(row.at("median_us")) / 1000.0;
    const double cpu = ob::number_or_nan(row.at("median_cpu_us")) / 1000.0;
    const double main_cpu = ob::number_or_nan(row.at("median_thread_cpu_us")) / 1000.0;
    out << "  " << std::left << std::setw(18) << row.at("scenario").get<std::string>() << std::setw(25) << planner
        << std::right << std::fixed << std::setprecision(2) << "median wall " << wall << " ms, CPU " << cpu
        << " ms (all threads), " << main_cpu << " ms (planning thread)\n";
  }
}

int run(const Options& opt) {
  for (const auto& p : opt.planners) {
    if (!hp::io::known_planner(p) && !ob::is_ompl_planner(p)) {
      std::string ompl;
      for (const std::string& name : ob::ompl_planner_names()) ompl += ", " + name;
      std::cerr << "handplan-ompl-bench: --planners: expected names from " << hp::io::planner_names() << ompl
                << "; got '" << p << "'\n";
      return kExitBadInput;
    }
  }
  std::string three_dir;
  bool view_pending = !opt.view_run.empty();
  if (view_pending) {
    try {
      three_dir = hp::view::find_three_dir(opt.three_dir);
    } catch (const hp::view::ViewError& e) {
      std::cerr << "handplan-ompl-bench: --view-run: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  std::vector<ob::ScenarioRuns> all;
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream references, threads;
  bool header = true;
  for (const auto& file : opt.scenarios) {
    hp::io::ScenarioFile s;
    try {
      s = hp::io::load_scenario(file);
    } catch (const hp::io::LoadError& e) {
      std::cerr << "handplan-ompl-bench: " << e.what() << "\n";
      return kExitBadInput;
    }
    ob::LogMeta meta;
    meta.ompl_version = ob::ompl_version();
    meta.status_names = ob::ompl_status_names();
    meta.host = host_name();
    meta.start_time = iso_now();
    meta.cpu_info = machine_text();
    meta.setup = method_text(opt, s);
    meta.first_seed = opt.seed;
    meta.time_limit_s = opt.time_limit_s;
    meta.runs = opt.runs;
    const auto t_start = std::chrono::steady_clock::now();

    ob::ScenarioRuns sr;
    sr.scenario = stem(file);
    {
      const hp::PlanningSpace space(s.robot.get());
      std::vector<hp::DofVector> line(2);
      if (space.from_joints(s.start.q, line[0]) == hp::Status::Ok && space.from_joints(s.goal.q, line[1]) == hp::Status::Ok) {
        const hp::io::Naturalness n = hp::io::path_naturalness(*s.robot, line);
        sr.straight_naturalness_mean = n.mean;
        sr.straight_pmd_radius_mean = n.radius_mean;
      }
    }
    for (const auto& planner : opt.planners) {
      ob::PlannerRuns pr;
      pr.planner = planner;
      for (int i = 0; i < opt.runs; ++i) {
        const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(i);
        if (hp::io::known_planner(planner)) {
          int code = kExitOk;
          pr.runs.push_back(run_handplan(s, planner, seed, &code, view_pending ? opt.view_run : "", three_dir,
                                         checker_kind(opt.checker), opt.paths));
          view_pending = false;
          if (code != kExitOk) return code;
        } else {
          pr.runs.push_back(run_ompl(s, planner, seed, opt));
        }
        std::cerr << "\r" << sr.scenario << " " << planner << ": " << i + 1 << "/" << opt.runs << "   " << std::flush;
      }
      sr.planners.push_back(std::move(pr));
    }
    std::cerr << "\r" << std::string(60, ' ') << "\r" << std::flush;
    meta.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    const nlohmann::json scenario_rows = ob::summary_rows(sr);
    if (!opt.json) {
      ob::print_table(std::cout, scenario_rows, header);
      header = false;
    }
    print_reference(references, s);
    print_threads(threads, scenario_rows);
    for (const auto& row : scenario_rows) rows.push_back(row);
    try {
      ob::write_benchmark_log(log_path(opt.log, sr.scenario, opt.scenarios.size() > 1), sr, meta);
    } catch (const std::exception& e) {
      std::cerr << "handplan-ompl-bench: " << e.what() << "\n";
      return kExitBadInput;
    }
    all.push_back(std::move(sr));
  }
  try {
    ob::write_csv(opt.csv, all);
  } catch (const std::exception& e) {
    std::cerr << "handplan-ompl-bench: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!opt.plot.empty()) {
    try {
      hp::io::write_bench_svg_file(rows, "handplan-ompl-bench: " + std::to_string(opt.runs) + " seeds per planner",
                                   opt.plot);
    } catch (const std::exception& e) {
      std::cerr << "handplan-ompl-bench: --plot: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  if (opt.json) {
    std::cout << rows.dump(2) << "\n";
  } else {
    std::cout << "naturalness: distance of the hand posture from the PMD 1-2 plane through b (11 glove coordinates)\n"
              << references.str() << "wall vs CPU time of OMPL's child processes:\n"
              << threads.str() << "machine: " << machine_text() << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"handplan's planners against OMPL's on the same scenarios, seeds and collision checker"};
  app.add_option("scenarios", opt.scenarios, "Scenario files")->required();
  app.add_option("--runs", opt.runs, "Seeds per planner")->check(CLI::PositiveNumber);
  app.add_option("--seed", opt.seed, "First seed (seeds S .. S+N-1)");
  app.add_flag("--json", opt.json, "Print the summary rows as one JSON array (handplan bench --json's keys)");
  app.add_option("--log", opt.log, "OMPL benchmark log (one per scenario: FILE-<scenario>.log when several)");
  app.add_option("--csv", opt.csv, "CSV of every run");
  app.add_option("--paths", opt.paths, "A folder: every solved run's path as <scenario>-<planner>-<seed>.json, for handplan validate");
  app.add_option("--time-limit", opt.time_limit_s, "OMPL: seconds per query")->check(CLI::PositiveNumber);
  app.add_option("--planners", opt.planners, "Planners to run")->delimiter(',');
  app.add_option("--checker", opt.checker,
                 "The collision check of every run: batched (the SIMD batch check, the default) or reference")
      ->check(CLI::IsMember({"batched", "reference"}));
  app.add_option("--plot", opt.plot, "SVG plot of the summary table (median time with p95 whiskers, checks)");
  app.add_option("--view-run", opt.view_run,
                 "The viewer's page (handplan view) of the first run of the first of handplan's planners in --planners");
  app.add_option("--three-dir", opt.three_dir, "The three npm package's folder for --view-run (as handplan view)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return run(opt);
}
