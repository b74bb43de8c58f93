// make_clutter: seeded random clutter (bars and boxes) around a scenario's
// grasp target, written as a new scenario (tools/scenes/clutter.hpp says how
// items are drawn and accepted; docs/SCENARIOS.md lists the committed ones).
//   make_clutter BASE.json --seed S --count N --out OUT.json [--radius R] [--keep NAMES] [--name NAME]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "clutter.hpp"
#include "json_reader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Seeded random clutter around a scenario's grasp target"};
  std::string base, out, keep = "all";
  handplan::scenes::ClutterOptions opt;
  app.add_option("base", base, "Base scenario (handplan-scenario/1)")->required();
  app.add_option("--seed", opt.seed, "Seed of the draw")->required();
  app.add_option("--count", opt.count, "Items to add")->required()->check(CLI::NonNegativeNumber);
  app.add_option("--out", out, "Output scenario file")->required();
  app.add_option("--radius", opt.region_radius, "Items' centres within this distance of the grasp target (m)")
      ->capture_default_str();
  app.add_option("--keep", keep, "Base obstacles to keep: all, none, or names separated by commas")->capture_default_str();
  app.add_option("--name", opt.name, "Scenario name (default clutter-<count>-seed<seed>)");
  bool block_rigid = false;
  app.add_flag("--block-rigid", block_rigid, "Let items touch the arm's and palm's direct sweep (FIND PATH often cannot pass then)");
  app.add_option("--max-draws", opt.max_draws, "Give up after this many draws")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  opt.clear_rigid_sweep = !block_rigid;
  if (keep != "all") {
    opt.keep_all = false;
    if (keep != "none") {
      std::size_t from = 0;
      while (from <= keep.size()) {
        const std::size_t comma = std::min(keep.find(',', from), keep.size());
        if (comma > from) opt.keep.push_back(keep.substr(from, comma - from));
        from = comma + 1;
      }
    }
  }
  // The command line as given, recorded in the scenario's description.
  opt.command = "make_clutter";
  for (int i = 1; i < argc; ++i) opt.command += std::string(" ") + argv[i];
  try {
    const auto r = handplan::scenes::make_clutter(base, opt);
    std::ofstream f(out);
    if (!f) {
      std::cerr << "make_clutter: --out: cannot write '" << out << "'\n";
      return 2;
    }
    f << r.scenario.dump(2) << "\n";
    std::printf("%s: %d items in %ld draws around the grasp target (%.4f, %.4f, %.4f) m; the first alone: %s\n",
                out.c_str(), opt.count, r.draws, r.target.x(), r.target.y(), r.target.z(),
                r.first_item_contact.empty() ? "-" : r.first_item_contact.c_str());
  } catch (const handplan::io::LoadError& e) {
    std::cerr << "make_clutter: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
