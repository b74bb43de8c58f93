// fit_pmd: PCA of hand postures (CSV: header of glove coordinate names, one
// normalized posture per row) into a PMD frame: mean, columns by decreasing
// variance, half-sides of the box that holds --inside of the samples.
// Prints handplan-pmd-fit/1 JSON (see tools/fitting/pmd_fit.hpp, docs/PMD_MODEL.md).
#include <CLI/CLI.hpp>

#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "pmd_fit.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Fit principal motion directions to hand postures (handplan-pmd-fit/1 JSON)"};
  std::string input, output;
  handplan::io::PmdFitOptions options;
  app.add_option("input", input, "CSV of postures: a header row of coordinate names, one sample per row")->required();
  app.add_option("--out", output, "write the JSON here instead of stdout");
  app.add_option("--inside", options.inside_target, "fraction of the samples the box must hold")
      ->check(CLI::Range(1e-9, 1.0))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const handplan::io::PostureTable table = handplan::io::read_posture_csv_file(input);
    const handplan::io::PmdFit fit = handplan::io::fit_pmd(table.samples, options);
    const std::string text = handplan::io::pmd_fit_json(fit, table.names, options).dump(2) + "\n";
    if (output.empty()) {
      std::cout << text;
    } else {
      std::ofstream out(output);
      if (!(out << text)) {
        std::cerr << "fit_pmd: cannot write " << output << "\n";
        return 2;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "fit_pmd: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
