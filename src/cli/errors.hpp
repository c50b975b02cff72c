// What every granmix program does with a failure: its exit status, the
// "<program>: error: ..." line on stderr, and the command line's own errors.
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace granmix::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // a failure while running
inline constexpr int kExitBadInput = 2;       // the config, an option or an output path
inline constexpr int kExitInterrupted = 130;  // stopped by SIGINT or SIGTERM (128 + SIGINT)

// The name that messages start with: "granmix" unless the program sets its own.
void set_program_name(std::string name);
const std::string& program_name();

// "<program>: error: <message>" on stderr, after whatever stdout holds.
void print_error(const std::string& message);

// The input stage of a command: runs `check` (reading the config or input
// file, checking options and the output path). Any bad input it reports (a
// ConfigError, OutputError or SpecError, or std::invalid_argument for a bad
// option) is printed and becomes kExitBadInput; otherwise kExitOk.
int check_input(const std::function<void()>& check);

// Parses the command line, which runs the chosen subcommand's callback if the
// app has subcommands. Returns the exit status when the program ends here:
// help or the version was asked for (0), an option is bad (printed with "run '<program>
// --help' for usage", kExitBadInput), or a failure no command foresaw
// ("out of memory", "unexpected failure: ...", kExitFailure). nullopt: go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

}  // namespace granmix::cli
