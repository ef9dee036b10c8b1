#pragma once
// Bounds on numeric options shared by several subcommands, written once. A value outside them
// is a CLI11 validation error: its message names the option, and main() exits 2.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstddef>
#include <string>

namespace plcbc::cli {

/// The largest --samples of verify and verify-clone: both draw every sample up front
/// (n doubles each), so 1e7 samples of a 12-state law already take about 1 GB.
inline constexpr std::size_t kMaxSamples = 10'000'000;

inline CLI::Option* add_samples_option(CLI::App* s, std::size_t& samples, const std::string& what) {
  return s->add_option("--samples", samples, what + " (1 to " + std::to_string(kMaxSamples) + ")")
      ->check(CLI::Range(std::size_t{1}, kMaxSamples));
}

/// A finite number > 0 (CLI::PositiveNumber lets NaN through and prints DBL_MAX in full).
inline CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& in) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(in, v) || !std::isfinite(v) || v <= 0)
          return "expected a finite number > 0, got '" + in + "'";
        return std::string();
      },
      "NUMBER > 0");
}

}  // namespace plcbc::cli
