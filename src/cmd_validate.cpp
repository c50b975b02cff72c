// `granmix validate`: run the engine on reference cases where kinetic theory
// makes a prediction and print one table (case, quantity, measured ± error,
// theory, deviation, tolerance, PASS/FAIL). Exit status 0 when every check
// passes, 1 when any fails. The cases are in src/validate/cases.cpp; the
// physics and the full-mode table in docs/validation.md.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "validate/cases.hpp"
#include "validate/report.hpp"

namespace granmix::cli {
namespace {

struct ValidateOptions {
  bool quick = false;
  std::string markdown;
  std::uint64_t seed = 1;
  int jobs = 0;  // 0: all cores (at most 2 by default, the machine is shared)
  bool quiet = false;
  std::vector<int> cases;
  std::string command_line;
};

int validate_command(const ValidateOptions& o) {
  validation::Options opt;
  opt.quick = o.quick;
  opt.seed = o.seed;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  opt.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::min(hw, 2u));
  opt.progress = !o.quiet;
  opt.cases = o.cases;
  std::ofstream md;
  if (!o.markdown.empty()) {
    md.open(o.markdown);
    if (!md) {
      print_error("cannot write " + o.markdown);
      return kExitBadInput;
    }
  }
  const auto started = std::chrono::steady_clock::now();
  validation::Table table;
  try {
    table = validation::run_validation(opt);
  } catch (const std::exception& e) {
    print_error(std::string("validation could not run: ") + e.what());
    return kExitFailure;
  }
  validation::RunInfo info;
  info.command = o.command_line;
  info.mode = o.quick ? "quick" : "full";
  info.machine = validation::cpu_model_name();
  info.cores = hw;
  info.jobs = opt.jobs;
  info.date = validation::utc_now();
  info.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  info.seed = o.seed;
  validation::print_text(std::cout, table, info);
  if (md.is_open()) {
    validation::print_markdown(md, table, info);
    if (!md) {
      print_error("failed writing " + o.markdown);
      return kExitFailure;
    }
  }
  return table.all_pass() ? kExitOk : kExitFailure;
}

}  // namespace

void add_validate_command(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<ValidateOptions>();
  auto* cmd = app.add_subcommand(
      "validate", "Compare the engine with kinetic theory on reference cases; exit 1 if any check fails");
  cmd->add_flag("--quick", options->quick, "Small systems, looser statistics (under a minute; run by ctest)");
  cmd->add_option("--markdown", options->markdown, "Also write the table as Markdown to this file");
  cmd->add_option("--seed", options->seed, "Base seed; every simulation's seed derives from it")
      ->capture_default_str()
      ->check(unsigned_64());
  cmd->add_option("-j,--jobs", options->jobs, "Simulations run in parallel (default: cores, at most 2)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--case", options->cases, "Run only these cases (1-11; repeatable)")->check(CLI::Range(1, 11));
  cmd->add_flag("-q,--quiet", options->quiet, "No progress lines on stderr");
  cmd->callback([options, cmd, &exit_status] {
    std::ostringstream line;
    line << "granmix validate";
    if (options->quick) line << " --quick";
    if (!options->markdown.empty()) line << " --markdown " << options->markdown;
    if (cmd->count("--seed")) line << " --seed " << options->seed;
    if (options->jobs > 0) line << " --jobs " << options->jobs;
    for (int c : options->cases) line << " --case " << c;
    options->command_line = line.str();
    exit_status = validate_command(*options);
  });
}

}  // namespace granmix::cli
