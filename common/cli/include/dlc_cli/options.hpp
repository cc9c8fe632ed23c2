#pragma once
// The command-line conventions every DLC program follows:
//  * --version prints the project version (and the git commit the build was made from);
//  * --help shows each option's default and an "Exit codes:" section;
//  * a bad option is one line "PROGRAM: --option: what is wrong" on stderr and exit code 2, before
//    any work starts;
//  * numbers are parsed strictly: plain decimal only (CLI11 alone reads 010 as octal, 0x10 as hex
//    and -1 as 2^64 - 1 for an unsigned option), no NaN or infinity, no trailing text, and within
//    a range that the message names.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace dlc::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

// "0.1.0 (commit 1a2b3c4d5e6f)", "0.1.0 (commit 1a2b3c4d5e6f, modified)" or "0.1.0" when the
// build was made outside a git checkout.
std::string version();

// Call on a fresh App, before adding options or subcommands (they inherit it): adds --version,
// shows defaults in --help and adds the footer "Exit codes: 0 ok, 1 failure, 2 bad input" followed
// by extra_exit_codes (e.g. "3 best-effort plan only"), when given.
void setup(CLI::App& app, const std::string& program, const std::string& extra_exit_codes = "");

// Parses the command line. nullopt: go on. Otherwise the exit code to return at once: 0 after
// --help or --version (printed on stdout), 2 after a usage error (one line on stderr).
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);

// One line "PROGRAM: message" on stderr; returns kExitBadInput, for checks after parse().
int bad_input(const std::string& program, const std::string& message);

// Strict parsers: the value, or nullopt for anything else than a plain decimal number (optional
// leading '-' for the signed and real ones; the real one also takes 1e-3 and .5; never nan, inf,
// hex, leading '+', spaces or trailing text).
std::optional<std::uint64_t> parse_unsigned(const std::string& text);
std::optional<std::int64_t> parse_signed(const std::string& text);
std::optional<double> parse_finite(const std::string& text);

// Validators for ->transform(...): refuse what the parsers above refuse and what lies outside the
// range, with a message naming the range and the value given; accepted text is rewritten to plain
// decimal so that CLI11's own conversion stores exactly the value that was checked.
CLI::Validator unsigned_in(std::uint64_t min, std::uint64_t max);
CLI::Validator signed_in(std::int64_t min, std::int64_t max);
CLI::Validator real_in(double min, double max);     // [min, max]
CLI::Validator real_above(double min, double max);  // (min, max]
CLI::Validator finite_real();                       // any finite number
// A random seed: any unsigned 64-bit value, but not a negative one (it would wrap).
CLI::Validator seed();

}  // namespace dlc::cli
