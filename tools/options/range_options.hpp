// Command-line numbers for every handplan program (the handplan command and
// handplan-controller): strict decimal text, a documented range, and an error
// for anything else -- no octal (010), no hexadecimal, no wrap (-1 as 2^64 - 1),
// no clamp (a seed past 2^63 - 1), no nan or inf. The range appears in
// --help and in the error message; CLI11 reports the error (the programs exit 2).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace handplan::options {

// "[+-]digits", no leading zero (but "0"), within int64 / uint64.
std::optional<std::int64_t> parse_integer(const std::string& text);
std::optional<std::uint64_t> parse_unsigned(const std::string& text);
// "[+-]digits[.digits][(e|E)[+-]digits]" or "[+-].digits[...]", finite.
std::optional<double> parse_real(const std::string& text);

// An interval of reals, each end open or closed.
struct RealRange {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const;
  std::string text() const;  // "(0, 3600]"
};

// The option's value lands in `target` (which keeps its default when the
// option is absent); the help text gets the range appended.
CLI::Option* add_integer_option(CLI::App& app, const std::string& name, std::int64_t& target, std::int64_t lo,
                                std::int64_t hi, const std::string& help);
CLI::Option* add_int_option(CLI::App& app, const std::string& name, int& target, int lo, int hi,
                            const std::string& help);
CLI::Option* add_unsigned_option(CLI::App& app, const std::string& name, std::uint64_t& target,
                                 const std::string& help);
CLI::Option* add_real_option(CLI::App& app, const std::string& name, double& target, const RealRange& range,
                             const std::string& help);

}  // namespace handplan::options
