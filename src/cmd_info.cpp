// `granmix info RUN.h5`: what a run's file holds, without the source: whether
// the run finished, the summary `granmix run` printed at its end, and the
// config it ran (every value, defaults included).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "io/h5_writer.hpp"
#include "render_common.hpp"
#include "run_summary.hpp"

namespace granmix::cli {

namespace {

// The file's state: complete, or saved part way (how far it got).
std::string completeness(const io::RunOutput& run) {
  if (run.completed) return "complete: the run finished";
  const double reached = run.samples.empty() ? -run.spec.run.relax_time : run.samples.back().tau;
  return "incomplete: saved part way, at tau = " + num(reached, "%.6g") + " of run.time = " +
         num(run.spec.run.time, "%.6g") + " (the viewer's Write HDF5, or a run saved as far as it got)";
}

}  // namespace

int info(const InfoOptions& options) {
  io::RunOutput run;
  io::FileOrigin origin;
  const auto load = [&] {
    origin = io::read_file_origin(options.input);
    run = io::read_run(options.input, io::Snapshots::skip);
  };
  if (const int status = check_input(load); status != kExitOk) return status;
  std::printf("granmix info: %s\n", options.input.c_str());
  std::printf("  file        %s\n", completeness(run).c_str());
  std::printf("  written by  granmix %s, file layout %d (docs/file-format.md)\n", origin.version.c_str(),
              origin.layout);
  print_run_summary(run, options.input);
  if (options.no_config) return kExitOk;
  std::printf("\n# the config of this run (/parameters/config): `granmix run` reads it as it is\n%s",
              run.config_text.c_str());
  if (!run.config_text.empty() && run.config_text.back() != '\n') std::printf("\n");
  return kExitOk;
}

void add_info_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand(
      "info", "Print what a run's file holds: whether it is complete, its summary and its config");
  cmd->add_option("input", o->input, "RUN.h5 written by granmix run, a campaign or the viewer")->required();
  cmd->add_flag("--no-config", o->no_config, "Leave out the config");
  cmd->callback([o, &exit_status] { exit_status = info(*o); });
}

}  // namespace granmix::cli
