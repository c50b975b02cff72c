// Option checks for the command lines, with messages a user can read:
// CLI11's own PositiveNumber prints its range up to the largest double.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace granmix::cli {

// A number > 0 ("must be a positive number (got '0')").
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !(value > 0.0))
          return "must be a positive number (got '" + text + "')";
        return {};
      },
      "POSITIVE");
}

// A number >= 0 ("must be zero or a positive number (got '-1')").
inline CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !(value >= 0.0))
          return "must be zero or a positive number (got '" + text + "')";
        return {};
      },
      "NONNEGATIVE");
}

}  // namespace granmix::cli
