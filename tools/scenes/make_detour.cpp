// make_detour: a seeded scene in which the arm must leave the straight
// start-goal line (tools/scenes/detour.hpp says how it is drawn and what is
// checked; docs/SCENARIOS.md lists the committed ones).
//   make_detour BASE.json --seed S --out OUT.json [--bars N] [--jitter X] [--keep NAMES] [--name NAME]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "detour.hpp"
#include "json_reader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"A seeded scene whose arm must detour around a blocker FIND PATH cannot pass"};
  std::string base, out, keep = "floor";
  handplan::scenes::DetourOptions opt;
  app.add_option("base", base, "Base scenario (handplan-scenario/1)")->required();
  app.add_option("--seed", opt.seed, "Seed of the draw")->required();
  app.add_option("--out", out, "Output scenario file")->required();
  app.add_option("--bars", opt.bars, "Bars across the hand's way")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--jitter", opt.arm_jitter, "Start and goal arm joints within this (normalized) of the base's")
      ->capture_default_str();
  app.add_option("--blocker-min", opt.blocker_min, "Smallest side of the blocker box (m)")->capture_default_str();
  app.add_option("--blocker-max", opt.blocker_max, "Largest side of the blocker box (m)")->capture_default_str();
  app.add_option("--spread-cover", opt.spread_cover,
                 "Blocker sides at least this times how far its point moves over the tube's box")
      ->capture_default_str();
  app.add_option("--keep", keep, "Base obstacles to keep: names separated by commas, or none")->capture_default_str();
  app.add_option("--reference-runs", opt.reference_runs, "RRT-Connect seeds that must each solve")->capture_default_str();
  app.add_option("--reference-checks", opt.reference_checks, "Check budget of each reference run")->capture_default_str();
  app.add_option("--name", opt.name, "Scenario name (default detour-seed<seed>)");
  app.add_option("--max-draws", opt.max_draws, "Give up after this many blockers drawn")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  opt.keep.clear();
  if (keep != "none") {
    std::size_t from = 0;
    while (from <= keep.size()) {
      const std::size_t comma = std::min(keep.find(',', from), keep.size());
      if (comma > from) opt.keep.push_back(keep.substr(from, comma - from));
      from = comma + 1;
    }
  }
  opt.command = "make_detour";
  for (int i = 1; i < argc; ++i) opt.command += std::string(" ") + argv[i];
  try {
    const auto r = handplan::scenes::make_detour(base, opt);
    std::ofstream f(out);
    if (!f) {
      std::cerr << "make_detour: --out: cannot write '" << out << "'\n";
      return 2;
    }
    f << r.scenario.dump(2) << "\n";
    std::printf("%s: %ld draws; tube blocked at layer %d of %d (%s); reference checks", out.c_str(), r.draws,
                r.blocked_layer, r.k_max, r.blocker.c_str());
    for (auto c : r.reference_checks) std::printf(" %lld", static_cast<long long>(c));
    std::printf("\n");
  } catch (const handplan::io::LoadError& e) {
    std::cerr << "make_detour: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
