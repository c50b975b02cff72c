// `granmix campaign`: the runs of a config's [ensemble] on all cores (or MPI
// ranks), resumable, aggregated into DIR/ensemble.h5. See campaign/campaign.hpp.
#include <CLI/CLI.hpp>

#include <memory>

#include "campaign/campaign.hpp"
#include "commands.hpp"

namespace granmix::cli {

void add_campaign_command(CLI::App& app, int& exit_status) {
  auto options = std::make_shared<campaign::CampaignOptions>();
  auto* cmd = app.add_subcommand(
      "campaign",
      "Run every replica and swept value of a config's [ensemble] (on all cores, or over MPI under mpirun), "
      "resumably, and aggregate them into DIR/ensemble.h5");
  cmd->add_option("config", options->config, "TOML config file with an [ensemble] section (see assets/paper.toml)")
      ->required();
  cmd->add_option("-o,--output", options->output,
                  "Campaign directory (created if needed; an existing one is resumed)")
      ->required();
  cmd->add_option("--set", options->overrides,
                  "Override a config value: section.key=value (repeatable; ensemble.replicas=8 works too)");
  cmd->add_option("-j,--jobs", options->jobs,
                  "Runs at once: threads (default or 0: all cores), or per MPI rank (default or 0: 1)");
  cmd->add_option("--checkpoint-every", options->checkpoint_every,
                  "Seconds between checkpoints of a run in progress (default 600; 0: only when interrupted)");
  cmd->add_flag("--dry-run", options->dry_run, "List the runs, their seeds and what is done; run nothing");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress display");
  cmd->callback([options, &exit_status] { exit_status = campaign::run_campaign(*options); });
}

}  // namespace granmix::cli
