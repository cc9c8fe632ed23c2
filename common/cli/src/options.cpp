#include "dlc_cli/options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace dlc::cli {
namespace {

template <typename T>
std::optional<T> parse_integer(const std::string& text) {
  // from_chars reads base 10 only and takes neither '+', spaces nor (for unsigned types) '-'.
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc{} || ptr != end) return std::nullopt;
  return value;
}

std::string format_real(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The exact decimal of v, which strtod reads back as v.
std::string exact_real(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

CLI::Validator real_validator(double min, double max, bool open_below) {
  const bool any =
      min == std::numeric_limits<double>::lowest() && max == std::numeric_limits<double>::max();
  const std::string range =
      any ? std::string("finite")
          : (open_below ? "(" : "[") + format_real(min) + ", " + format_real(max) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::optional<double> v = parse_finite(text);
        const bool inside = v && (open_below ? *v > min : *v >= min) && *v <= max;
        if (!inside)
          return any ? "expected a finite number, got '" + text + "'"
                     : "expected a number in " + range + ", got '" + text + "'";
        text = exact_real(*v);
        return "";
      },
      range);
}

}  // namespace

void setup(CLI::App& app, const std::string& program, const std::string& extra_exit_codes) {
  app.name(program);
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", program + " " + version(),
                       "print the version (and the git commit of the build) and exit");
  app.footer("Exit codes: 0 ok, 1 failure, 2 bad input" +
             (extra_exit_codes.empty() ? std::string() : ", " + extra_exit_codes) + ".");
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      app.exit(e, std::cout, std::cerr);  // --help or --version, on stdout
      return kExitOk;
    }
    std::string message = e.what();
    for (char& c : message)
      if (c == '\n') c = ' ';
    return bad_input(app.get_name(), message + " (see --help)");
  }
  return std::nullopt;
}

int bad_input(const std::string& program, const std::string& message) {
  std::cerr << program << ": " << message << "\n";
  return kExitBadInput;
}

std::optional<std::uint64_t> parse_unsigned(const std::string& text) {
  return parse_integer<std::uint64_t>(text);
}

std::optional<std::int64_t> parse_signed(const std::string& text) {
  return parse_integer<std::int64_t>(text);
}

std::optional<double> parse_finite(const std::string& text) {
  if (text.empty() || text.front() == '+') return std::nullopt;
  double value = 0;
  const char* end = text.data() + text.size();
  // chars_format::general: no hex floats; out-of-range values are an error, not +-inf.
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

CLI::Validator unsigned_in(std::uint64_t min, std::uint64_t max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::optional<std::uint64_t> v = parse_unsigned(text);
        if (!v || *v < min || *v > max)
          return "expected a whole number in " + range + ", got '" + text + "'";
        text = std::to_string(*v);
        return "";
      },
      range);
}

CLI::Validator signed_in(std::int64_t min, std::int64_t max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::optional<std::int64_t> v = parse_signed(text);
        if (!v || *v < min || *v > max)
          return "expected a whole number in " + range + ", got '" + text + "'";
        text = std::to_string(*v);
        return "";
      },
      range);
}

CLI::Validator real_in(double min, double max) {
  return real_validator(min, max, false);
}

CLI::Validator real_above(double min, double max) {
  return real_validator(min, max, true);
}

CLI::Validator finite_real() {
  return real_validator(std::numeric_limits<double>::lowest(), std::numeric_limits<double>::max(),
                        false);
}

CLI::Validator seed() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<std::uint64_t> v = parse_unsigned(text);
        if (!v)
          return "expected a whole number in [0, 18446744073709551615] (a negative seed would "
                 "wrap), got '" +
                 text + "'";
        text = std::to_string(*v);
        return "";
      },
      "[0, 2^64-1]");
}

}  // namespace dlc::cli
