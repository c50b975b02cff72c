// Helpers of the config tests: the spec a config text gives, and the error
// message it is refused with.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/config.hpp"

namespace granmix::io::test {

// The error message for a config that must be rejected.
inline std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_config_string(text, overrides, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "config was accepted:\n" << text;
  return "";
}

inline Spec spec_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_config_string(text, overrides, "test.toml").spec;
}

}  // namespace granmix::io::test
