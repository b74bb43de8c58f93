// handplan_result_diff HOST.json TARGET.json
// Compares a firmware image's printed result with `handplan plan --json` for
// the same scenario and seed: every value the host printed must be in the
// firmware's output and equal to it, bit for bit (numbers as doubles), except
// time_us (each side's own clock); the firmware's own "firmware" member is
// ignored. Walks the members in the firmware's order (the CLI writer's
// logical order: summary, path, diagnostics) and names the first divergence.
// Exit 0 identical, 1 different, 2 bad input.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

using Json = nlohmann::ordered_json;

struct Difference {
  std::string where;
  std::string host;
  std::string firmware;
};

std::string text(const Json& j) {
  if (j.is_number_float()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", j.get<double>());
    return buf;
  }
  return j.dump();
}

void compare(const Json& host, const Json& fw, const std::string& where, std::vector<Difference>& out) {
  if (host.is_number() && fw.is_number()) {
    // Integers and doubles alike: equal values (exact doubles on both sides).
    const bool same = host.is_number_float() || fw.is_number_float()
                          ? host.get<double>() == fw.get<double>()
                          : host.get<long long>() == fw.get<long long>();
    if (!same) out.push_back({where, text(host), text(fw)});
    return;
  }
  if (host.type() != fw.type()) {
    out.push_back({where, text(host), text(fw)});
    return;
  }
  if (host.is_object()) {
    for (auto it = fw.begin(); it != fw.end(); ++it) {
      if (where.empty() && (it.key() == "time_us" || it.key() == "firmware")) continue;
      const std::string at = where.empty() ? it.key() : where + "." + it.key();
      if (!host.contains(it.key())) {
        out.push_back({at, "(absent)", text(it.value())});
        continue;
      }
      compare(host[it.key()], it.value(), at, out);
    }
    for (auto it = host.begin(); it != host.end(); ++it) {
      if (where.empty() && it.key() == "time_us") continue;
      if (!fw.contains(it.key())) out.push_back({where.empty() ? it.key() : where + "." + it.key(), text(it.value()), "(absent)"});
    }
    return;
  }
  if (host.is_array()) {
    const std::size_t n = std::min(host.size(), fw.size());
    for (std::size_t i = 0; i < n; ++i) compare(host[i], fw[i], where + "[" + std::to_string(i) + "]", out);
    if (host.size() != fw.size()) {
      out.push_back({where + ".length", std::to_string(host.size()), std::to_string(fw.size())});
    }
    return;
  }
  if (host != fw) out.push_back({where, text(host), text(fw)});
}

Json load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  return Json::parse(in);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Compare a firmware image's result JSON with the host's `handplan plan --json`"};
  std::string host_path, fw_path;
  app.add_option("host", host_path, "The host's result (handplan plan --json)")->required();
  app.add_option("firmware", fw_path, "The firmware's result")->required();
  CLI11_PARSE(app, argc, argv);
  Json host, fw;
  try {
    host = load(host_path);
    fw = load(fw_path);
  } catch (const std::exception& e) {
    std::cerr << "handplan_result_diff: " << e.what() << "\n";
    return 2;
  }
  std::vector<Difference> diffs;
  compare(host, fw, "", diffs);
  if (diffs.empty()) {
    std::cout << "identical: every value both printed is equal (time_us aside)\n";
    return 0;
  }
  std::cout << "different: " << diffs.size() << " value(s); the first divergence is at " << diffs[0].where
            << ": host " << diffs[0].host << ", target " << diffs[0].firmware << "\n";
  for (std::size_t i = 1; i < diffs.size() && i < 20; ++i) {
    std::cout << "  " << diffs[i].where << ": host " << diffs[i].host << ", target " << diffs[i].firmware << "\n";
  }
  return 1;
}
