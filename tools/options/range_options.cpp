#include "range_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "json_reader.hpp"

namespace handplan::options {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The digits of an integer literal after its sign, or nullopt.
std::optional<std::string> integer_digits(const std::string& text, bool* negative) {
  std::size_t i = 0;
  *negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) *negative = text[i++] == '-';
  const std::string digits = text.substr(i);
  if (digits.empty()) return std::nullopt;
  for (char c : digits) {
    if (!is_digit(c)) return std::nullopt;
  }
  if (digits.size() > 1 && digits[0] == '0') return std::nullopt;  // 010: octal to some readers, so refused
  return digits;
}

// Accumulates decimal digits into a uint64, or nullopt past its range.
std::optional<std::uint64_t> accumulate(const std::string& digits) {
  std::uint64_t v = 0;
  for (char c : digits) {
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) return std::nullopt;
    v = v * 10 + d;
  }
  return v;
}

std::string real_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string quoted_arg(const std::string& text) { return io::printable(text); }

}  // namespace

std::optional<std::int64_t> parse_integer(const std::string& text) {
  bool negative = false;
  const auto digits = integer_digits(text, &negative);
  if (!digits) return std::nullopt;
  const auto u = accumulate(*digits);
  if (!u) return std::nullopt;
  const auto max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (!negative) {
    if (*u > max) return std::nullopt;
    return static_cast<std::int64_t>(*u);
  }
  if (*u > max + 1) return std::nullopt;
  return *u == max + 1 ? std::numeric_limits<std::int64_t>::min() : -static_cast<std::int64_t>(*u);
}

std::optional<std::uint64_t> parse_unsigned(const std::string& text) {
  bool negative = false;
  const auto digits = integer_digits(text, &negative);
  if (!digits || (negative && *digits != "0")) return std::nullopt;
  return accumulate(*digits);
}

std::optional<double> parse_real(const std::string& text) {
  // Check the syntax first: strtod also takes hexadecimal, "inf", "nan" and leading blanks.
  std::size_t i = 0;
  const std::size_t n = text.size();
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = 0;
  while (i < n && is_digit(text[i])) ++i, ++mantissa;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && is_digit(text[i])) ++i, ++mantissa;
  }
  if (mantissa == 0) return std::nullopt;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exponent = 0;
    while (i < n && is_digit(text[i])) ++i, ++exponent;
    if (exponent == 0) return std::nullopt;
  }
  if (i != n) return std::nullopt;
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(v)) return std::nullopt;  // 1e309
  return v;
}

bool RealRange::contains(double v) const {
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string RealRange::text() const {
  auto end = [](double v) {
    if (v == std::numeric_limits<double>::max()) return std::string("max double");
    return real_text(v);
  };
  return std::string(lo_open ? "(" : "[") + end(lo) + ", " + end(hi) + (hi_open ? ")" : "]");
}

CLI::Option* add_integer_option(CLI::App& app, const std::string& name, std::int64_t& target, std::int64_t lo,
                                std::int64_t hi, const std::string& help) {
  const std::string range = io::integer_range_text(lo, hi);
  auto* opt = app.add_option_function<std::string>(
      name, [&target](const std::string& text) { target = *parse_integer(text); },
      help + "; decimal, " + range);
  opt->check(CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = parse_integer(text);
        if (!v || *v < lo || *v > hi) return "expected a decimal integer in " + range + ", got " + quoted_arg(text);
        return std::string();
      },
      "", "integer range"));
  opt->type_name("INT");
  return opt;
}

CLI::Option* add_int_option(CLI::App& app, const std::string& name, int& target, int lo, int hi,
                            const std::string& help) {
  const std::string range = io::integer_range_text(lo, hi);
  auto* opt = app.add_option_function<std::string>(
      name, [&target](const std::string& text) { target = static_cast<int>(*parse_integer(text)); },
      help + "; decimal, " + range);
  opt->check(CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = parse_integer(text);
        if (!v || *v < lo || *v > hi) return "expected a decimal integer in " + range + ", got " + quoted_arg(text);
        return std::string();
      },
      "", "integer range"));
  opt->type_name("INT");
  return opt;
}

CLI::Option* add_unsigned_option(CLI::App& app, const std::string& name, std::uint64_t& target,
                                 const std::string& help) {
  auto* opt = app.add_option_function<std::string>(
      name, [&target](const std::string& text) { target = *parse_unsigned(text); },
      help + "; decimal, 0 .. 2^64 - 1");
  opt->check(CLI::Validator(
      [](std::string& text) -> std::string {
        if (!parse_unsigned(text)) return "expected a decimal integer in 0 .. 2^64 - 1, got " + quoted_arg(text);
        return std::string();
      },
      "", "unsigned range"));
  opt->type_name("UINT");
  return opt;
}

CLI::Option* add_real_option(CLI::App& app, const std::string& name, double& target, const RealRange& range,
                             const std::string& help) {
  const std::string text = range.text();
  auto* opt = app.add_option_function<std::string>(
      name, [&target](const std::string& value) { target = *parse_real(value); },
      help + "; decimal, in " + text);
  opt->check(CLI::Validator(
      [range, text](std::string& value) -> std::string {
        const auto v = parse_real(value);
        if (!v || !range.contains(*v)) return "expected a decimal number in " + text + ", got " + quoted_arg(value);
        return std::string();
      },
      "", "real range"));
  opt->type_name("NUMBER");
  return opt;
}

}  // namespace handplan::options
