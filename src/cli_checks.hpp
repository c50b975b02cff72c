// Option checks for the command lines, with messages a user can read:
// CLI11's own PositiveNumber prints its range up to the largest double.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace granmix::cli {

// A number for which accept(value) holds, else "must be <what> (got '...')".
template <class Accept>
CLI::Validator number_check(Accept accept, const std::string& what, const std::string& name) {
  return CLI::Validator(
      [accept, what](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !accept(value))
          return "must be " + what + " (got '" + text + "')";
        return {};
      },
      name);
}

inline CLI::Validator positive_number() {
  return number_check([](double x) { return x > 0.0; }, "a positive number", "POSITIVE");
}

inline CLI::Validator non_negative_number() {
  return number_check([](double x) { return x >= 0.0; }, "zero or a positive number", "NONNEGATIVE");
}

}  // namespace granmix::cli
