// Exit statuses and error messages. See errors.hpp.
#include "cli/errors.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>

#include "granmix/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"

namespace granmix::cli {

namespace {
std::string& name_storage() {
  static std::string name = "granmix";
  return name;
}
}  // namespace

void set_program_name(std::string name) { name_storage() = std::move(name); }

const std::string& program_name() { return name_storage(); }

void print_error(const std::string& message) {
  std::fflush(stdout);
  std::fprintf(stderr, "%s: error: %s\n", program_name().c_str(), message.c_str());
  std::fflush(stderr);
}

int check_input(const std::function<void()>& check) {
  try {
    check();
  } catch (const io::ConfigError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const io::OutputError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const SpecError& e) {
    print_error(e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    print_error(e.what());
    return kExitBadInput;
  }
  return kExitOk;
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    print_error(e.what());
    std::fprintf(stderr, "run '%s --help' for usage\n", program_name().c_str());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return kExitFailure;
  } catch (const std::exception& e) {
    // a failure no command foresaw: said, not an abort
    print_error(std::string("unexpected failure: ") + e.what());
    return kExitFailure;
  }
  return std::nullopt;
}

}  // namespace granmix::cli
