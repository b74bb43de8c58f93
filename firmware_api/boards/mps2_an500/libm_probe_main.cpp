// A second image for mps2-an500: prints, for kLibmProbeCount seeded inputs,
// the bits of sin(angle), cos(angle) and pow(u, 1/3) computed by newlib's libm
// (one line each, 3 x 16 hex digits), then exits 0. See libm_probe.hpp.
#include <cmath>
#include <cstring>

#include "libm_probe.hpp"
#include "semihosting.hpp"

namespace {

void hex64(double v, char* out) noexcept {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  static const char kHex[] = "0123456789abcdef";
  for (int i = 15; i >= 0; --i) {
    out[i] = kHex[b & 0xF];
    b >>= 4;
  }
}

}  // namespace

extern "C" int handplan_firmware_main() {
  namespace board = handplan::board;
  board::LibmProbeStream stream;
  // volatile: the arm resampling's exponent is 1.0 / n at run time, not a constant.
  volatile int n = 3;
  const double third = 1.0 / n;
  board::semihost_write0("----- BEGIN handplan-libm-probe -----\n");
  char line[3 * 17 + 1];
  for (int i = 0; i < board::kLibmProbeCount; ++i) {
    const board::LibmProbeInput in = stream.next();
    hex64(std::sin(in.angle), line);
    line[16] = ' ';
    hex64(std::cos(in.angle), line + 17);
    line[33] = ' ';
    hex64(std::pow(in.u, third), line + 34);
    line[50] = '\n';
    line[51] = '\0';
    board::semihost_write0(line);
  }
  board::semihost_write0("----- END handplan-libm-probe -----\n");
  return 0;
}
