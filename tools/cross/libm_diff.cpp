// handplan_libm_diff PROBE.txt
// Reads the libm probe image's output (firmware_api/boards/mps2_an500/
// libm_probe_main.cpp: sin, cos and pow bits for a seeded input stream),
// recomputes each value with this machine's libm and counts the differences
// (and their size in units in the last place). Exit 0 when all agree, 1 when
// some differ, 2 on bad input.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "libm_probe.hpp"

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

struct Tally {
  const char* name;
  int differ = 0;
  std::uint64_t max_ulps = 0;
  int first = -1;
  double first_input = 0.0, host = 0.0, target = 0.0;

  void add(int i, double input, double host_value, std::uint64_t target_bits) {
    const std::uint64_t h = bits(host_value);
    if (h == target_bits) return;
    double t = 0.0;
    std::memcpy(&t, &target_bits, sizeof t);
    ++differ;
    // Same sign and finite: the distance of the bit patterns is the ulp count.
    const std::uint64_t ulps = h > target_bits ? h - target_bits : target_bits - h;
    if (ulps > max_ulps) max_ulps = ulps;
    if (first < 0) {
      first = i;
      first_input = input;
      host = host_value;
      target = t;
    }
  }
  void print(int total) const {
    std::printf("  %-4s %6d of %d differ", name, differ, total);
    if (differ > 0) {
      std::printf(" (at most %" PRIu64 " ulp); first at input %d: x = %.17g, host %.17g, target %.17g", max_ulps,
                  first, first_input, host, target);
    }
    std::printf("\n");
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: handplan_libm_diff PROBE.txt\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "handplan_libm_diff: cannot read '" << argv[1] << "'\n";
    return 2;
  }
  handplan::board::LibmProbeStream stream;
  volatile int n = 3;
  const double third = 1.0 / n;
  Tally sin_t{"sin"}, cos_t{"cos"}, pow_t{"pow"};
  std::string line;
  bool inside = false;
  int count = 0;
  while (std::getline(in, line)) {
    if (line == "----- BEGIN handplan-libm-probe -----") {
      inside = true;
      continue;
    }
    if (line == "----- END handplan-libm-probe -----") break;
    if (!inside) continue;
    std::uint64_t s = 0, c = 0, p = 0;
    if (std::sscanf(line.c_str(), "%16" SCNx64 " %16" SCNx64 " %16" SCNx64, &s, &c, &p) != 3) {
      std::cerr << "handplan_libm_diff: line " << count << ": expected three 64-bit hex values\n";
      return 2;
    }
    const handplan::board::LibmProbeInput x = stream.next();
    sin_t.add(count, x.angle, std::sin(x.angle), s);
    cos_t.add(count, x.angle, std::cos(x.angle), c);
    pow_t.add(count, x.u, std::pow(x.u, third), p);
    ++count;
  }
  if (count != handplan::board::kLibmProbeCount) {
    std::cerr << "handplan_libm_diff: " << count << " probe lines, expected " << handplan::board::kLibmProbeCount << "\n";
    return 2;
  }
  std::printf("libm: the target's results against this machine's, %d seeded inputs:\n", count);
  sin_t.print(count);
  cos_t.print(count);
  pow_t.print(count);
  return sin_t.differ + cos_t.differ + pow_t.differ == 0 ? 0 : 1;
}
