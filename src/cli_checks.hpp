// Option checks for the command lines, with messages a user can read:
// CLI11's own PositiveNumber prints its range up to the largest double.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>
#include <utility>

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

// "WIDTHxHEIGHT" in pixels, each within [16, 16384] (the OSMesa context's
// limit; X cannot make a window wider than 32767), or nothing.
inline std::optional<std::pair<int, int>> parse_image_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return {};
  if (w < 16 || h < 16 || w > 16384 || h > 16384) return {};
  return std::pair{w, h};
}
inline std::string image_size_rule() { return "WIDTHxHEIGHT in pixels, each 16 ... 16384"; }

}  // namespace granmix::cli
