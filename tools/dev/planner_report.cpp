// Developer tool: Markdown and CSV figures from `handplan bench --json` rows
// (tools/bench/planner_figures.sh writes docs/figures/ with it).
//   planner_report table BENCH.json --subject P --baseline B --md OUT.md --csv OUT.csv [--note TEXT]...
//       per scene and planner: success, median and p95 time, median checks,
//       median dimension, naturalness_mean, pmd_radius_mean; then the subject
//       against the baseline per scene (time and checks ratios, naturalness),
//       with geometric means and maxima.
//   planner_report sweep LABEL=BENCH.json... --subject P --baseline-file B.json --baseline B --md OUT.md --csv OUT.csv
//       one row per labelled run of the subject (e.g. a parameter's values):
//       the geometric mean and the largest ratio to the baseline, the lowest
//       success rate, the scenes solved above j = 1.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Json = nlohmann::json;

Json read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  return Json::parse(in);
}

double num(const Json& row, const char* key) {
  const auto it = row.find(key);
  return it != row.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string fmt(double v, int precision) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

// rows[scenario][planner]
using Rows = std::map<std::string, std::map<std::string, Json>>;

Rows index(const Json& rows, std::vector<std::string>* scene_order) {
  Rows out;
  for (const Json& r : rows) {
    const std::string s = r.at("scenario").get<std::string>();
    if (scene_order != nullptr && out.find(s) == out.end()) scene_order->push_back(s);
    out[s][r.at("planner").get<std::string>()] = r;
  }
  return out;
}

struct Ratios {
  double log_time = 0.0, log_checks = 0.0, log_length = 0.0, max_time = 0.0, max_checks = 0.0;
  double min_success = 1.0;
  int scenes = 0, above_j1 = 0, natural_not_higher = 0, natural_scenes = 0;
  double natural_sum_subject = 0.0, natural_sum_baseline = 0.0, radius_sum_subject = 0.0, radius_sum_baseline = 0.0;
  double geo_time() const { return scenes > 0 ? std::exp(log_time / scenes) : std::nan(""); }
  double geo_checks() const { return scenes > 0 ? std::exp(log_checks / scenes) : std::nan(""); }
  double geo_length() const { return scenes > 0 ? std::exp(log_length / scenes) : std::nan(""); }
};

Ratios compare(const Rows& subject_rows, const Rows& baseline_rows, const std::string& subject,
               const std::string& baseline) {
  Ratios r;
  for (const auto& [scene, planners] : subject_rows) {
    const auto s = planners.find(subject);
    const auto b_scene = baseline_rows.find(scene);
    if (s == planners.end() || b_scene == baseline_rows.end()) continue;
    const auto b = b_scene->second.find(baseline);
    if (b == b_scene->second.end()) continue;
    const double t = num(s->second, "median_us") / num(b->second, "median_us");
    const double c = num(s->second, "median_checks") / num(b->second, "median_checks");
    ++r.scenes;
    r.log_time += std::log(t);
    r.log_checks += std::log(c);
    r.log_length += std::log(num(s->second, "median_path_length") / num(b->second, "median_path_length"));
    r.max_time = std::fmax(r.max_time, t);
    r.max_checks = std::fmax(r.max_checks, c);
    r.min_success = std::fmin(r.min_success, num(s->second, "success_rate"));
    r.above_j1 += num(s->second, "median_dimension") > 1.0 ? 1 : 0;
    const double ns = num(s->second, "naturalness_mean"), nb = num(b->second, "naturalness_mean");
    if (std::isfinite(ns) && std::isfinite(nb)) {
      ++r.natural_scenes;
      r.natural_not_higher += ns <= nb + 0.01 ? 1 : 0;
      r.natural_sum_subject += ns;
      r.natural_sum_baseline += nb;
      r.radius_sum_subject += num(s->second, "pmd_radius_mean");
      r.radius_sum_baseline += num(b->second, "pmd_radius_mean");
    }
  }
  return r;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << text;
}

int table(const std::string& bench, const std::string& subject, const std::string& baseline, const std::string& md_path,
          const std::string& csv_path, const std::vector<std::string>& notes) {
  const Json rows = read(bench);
  std::vector<std::string> scenes;
  const Rows by = index(rows, &scenes);
  std::vector<std::string> planners;
  for (const Json& r : rows) {
    const std::string p = r.at("planner").get<std::string>();
    bool seen = false;
    for (const auto& q : planners) seen = seen || q == p;
    if (!seen) planners.push_back(p);
  }
  std::ostringstream md, csv;
  for (const auto& n : notes) md << n << "\n\n";
  md << "| scene | planner | success | median ms | p95 ms | checks | j | naturalness | PMD radius |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  csv << "scenario,planner,runs,success_rate,median_us,p95_us,median_checks,median_dimension,naturalness_mean,"
         "pmd_radius_mean,median_path_length\n";
  for (const auto& scene : scenes) {
    for (const auto& p : planners) {
      const auto it = by.at(scene).find(p);
      if (it == by.at(scene).end()) continue;
      const Json& r = it->second;
      md << "| " << scene << " | " << p << " | " << fmt(num(r, "success_rate") * num(r, "runs"), 0) << "/"
         << fmt(num(r, "runs"), 0) << " | " << fmt(num(r, "median_us") / 1000.0, 2) << " | "
         << fmt(num(r, "p95_us") / 1000.0, 2) << " | " << fmt(num(r, "median_checks"), 0) << " | "
         << fmt(num(r, "median_dimension"), 1) << " | " << fmt(num(r, "naturalness_mean"), 3) << " | "
         << fmt(num(r, "pmd_radius_mean"), 3) << " |\n";
      csv << scene << "," << p << "," << fmt(num(r, "runs"), 0) << "," << fmt(num(r, "success_rate"), 4) << ","
          << fmt(num(r, "median_us"), 1) << "," << fmt(num(r, "p95_us"), 1) << "," << fmt(num(r, "median_checks"), 1)
          << "," << fmt(num(r, "median_dimension"), 1) << "," << fmt(num(r, "naturalness_mean"), 5) << ","
          << fmt(num(r, "pmd_radius_mean"), 5) << "," << fmt(num(r, "median_path_length"), 4) << "\n";
    }
  }
  md << "\n" << subject << " against " << baseline << " (same run; \"straight\": the straight start-goal "
     << "motion's value, free or not):\n\n"
     << "| scene | time ratio | checks ratio | naturalness " << subject << " / " << baseline << " / straight | PMD radius "
     << subject << " / " << baseline << " / straight |\n|---|---|---|---|---|\n";
  for (const auto& scene : scenes) {
    const auto s = by.at(scene).find(subject), b = by.at(scene).find(baseline);
    if (s == by.at(scene).end() || b == by.at(scene).end()) continue;
    md << "| " << scene << " | " << fmt(num(s->second, "median_us") / num(b->second, "median_us"), 2) << " | "
       << fmt(num(s->second, "median_checks") / num(b->second, "median_checks"), 2) << " | "
       << fmt(num(s->second, "naturalness_mean"), 3) << " / " << fmt(num(b->second, "naturalness_mean"), 3) << " / "
       << fmt(num(s->second, "straight_naturalness_mean"), 3) << " | " << fmt(num(s->second, "pmd_radius_mean"), 3)
       << " / " << fmt(num(b->second, "pmd_radius_mean"), 3) << " / " << fmt(num(s->second, "straight_pmd_radius_mean"), 3)
       << " |\n";
  }
  const Ratios r = compare(by, by, subject, baseline);
  md << "\nOver " << r.scenes << " scenes: geometric mean time ratio " << fmt(r.geo_time(), 3) << " (largest "
     << fmt(r.max_time, 3) << "), checks ratio " << fmt(r.geo_checks(), 3) << " (largest " << fmt(r.max_checks, 3)
     << "); naturalness_mean no higher than " << baseline << "'s + 0.01 on " << r.natural_not_higher << " of "
     << r.natural_scenes << " scenes, mean " << fmt(r.natural_sum_subject / r.natural_scenes, 3) << " against "
     << fmt(r.natural_sum_baseline / r.natural_scenes, 3) << "; PMD radius mean "
     << fmt(r.radius_sum_subject / r.natural_scenes, 3) << " against " << fmt(r.radius_sum_baseline / r.natural_scenes, 3)
     << ".\n";
  write(md_path, md.str());
  write(csv_path, csv.str());
  return 0;
}

int sweep(const std::vector<std::string>& labelled, const std::string& subject, const std::string& baseline_file,
          const std::string& baseline, const std::string& md_path, const std::string& csv_path,
          const std::vector<std::string>& notes) {
  const Rows base = index(read(baseline_file), nullptr);
  std::ostringstream md, csv;
  for (const auto& n : notes) md << n << "\n\n";
  md << "| run | time ratio, geometric mean | largest | checks ratio, geometric mean | largest | path length ratio, "
        "geometric mean | lowest success | scenes above j = 1 |\n|---|---|---|---|---|---|---|---|\n";
  csv << "run,geo_time_ratio,max_time_ratio,geo_checks_ratio,max_checks_ratio,geo_length_ratio,min_success,"
         "scenes_above_j1,scenes\n";
  for (const auto& item : labelled) {
    const auto eq = item.rfind('=');  // a label may hold "=", a file name does not
    if (eq == std::string::npos) throw std::runtime_error("expected LABEL=FILE, got '" + item + "'");
    const std::string label = item.substr(0, eq);
    const Ratios r = compare(index(read(item.substr(eq + 1)), nullptr), base, subject, baseline);
    md << "| " << label << " | " << fmt(r.geo_time(), 3) << " | " << fmt(r.max_time, 3) << " | "
       << fmt(r.geo_checks(), 3) << " | " << fmt(r.max_checks, 3) << " | " << fmt(r.geo_length(), 3) << " | "
       << fmt(r.min_success, 3) << " | " << r.above_j1 << " of " << r.scenes << " |\n";
    csv << label << "," << fmt(r.geo_time(), 4) << "," << fmt(r.max_time, 4) << "," << fmt(r.geo_checks(), 4) << ","
        << fmt(r.max_checks, 4) << "," << fmt(r.geo_length(), 4) << "," << fmt(r.min_success, 4) << "," << r.above_j1
        << "," << r.scenes << "\n";
  }
  write(md_path, md.str());
  write(csv_path, csv.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Markdown and CSV figures from handplan bench --json rows"};
  app.require_subcommand(1);
  std::string subject, baseline = "rrtc", md, csv, bench, baseline_file;
  std::vector<std::string> notes, labelled;
  CLI::App* t = app.add_subcommand("table", "Per scene and planner, and the subject against the baseline");
  t->add_option("bench", bench, "handplan bench --json output")->required();
  CLI::App* s = app.add_subcommand("sweep", "Labelled runs of the subject against one baseline run");
  s->add_option("runs", labelled, "LABEL=BENCH.json ...")->required();
  s->add_option("--baseline-file", baseline_file, "The baseline's bench --json output")->required();
  for (CLI::App* c : {t, s}) {
    c->add_option("--subject", subject, "The planner compared")->required();
    c->add_option("--baseline", baseline, "The planner compared with")->capture_default_str();
    c->add_option("--md", md, "Markdown output")->required();
    c->add_option("--csv", csv, "CSV output")->required();
    c->add_option("--note", notes, "A paragraph written before the table (repeatable)");
  }
  CLI11_PARSE(app, argc, argv);
  try {
    if (t->parsed()) return table(bench, subject, baseline, md, csv, notes);
    return sweep(labelled, subject, baseline_file, baseline, md, csv, notes);
  } catch (const std::exception& e) {
    std::cerr << "planner_report: " << e.what() << "\n";
    return 2;
  }
}
