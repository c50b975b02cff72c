// granmix: event-driven molecular dynamics of vibrated granular mixtures.
// Every subcommand lives in its own cmd_<name>.cpp and registers itself here.
#include <CLI/CLI.hpp>
#include <hdf5.h>

#include <optional>
#include <string>

#include "commands.hpp"
#include "io/version.hpp"

// The programs granmix builds, for `granmix --help`.
constexpr const char* kPrograms = R"(Programs:
  granmix          this program: the commands above; `granmix COMMAND --help` for each
  granmix-viewer   the live viewer: watch and steer a run while it simulates
                   (`granmix-viewer [CONFIG.toml]`; built with GRANMIX_WITH_VIEWER)
The files they write: docs/file-format.md. Every config key: README.md.)";

int main(int argc, char** argv) {
  // Every file is closed by its writer or reader. A file whose write failed
  // (a full disk) cannot be closed: HDF5's own clean-up at exit would try to
  // flush it again and crash, so it is left out. Must precede any HDF5 call.
  H5dont_atexit();
  CLI::App app{"granmix: event-driven MD of vibrated granular mixtures"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("granmix ") + granmix::io::version_text(),
                       "Print granmix's version (and the git commit it was built from) and exit");
  app.footer(kPrograms);
  int exit_status = granmix::cli::kExitOk;
  granmix::cli::add_run_command(app, exit_status);
  granmix::cli::add_bench_command(app, exit_status);
  granmix::cli::add_validate_command(app, exit_status);
  granmix::cli::add_campaign_command(app, exit_status);
  granmix::cli::add_info_command(app, exit_status);
#ifdef GRANMIX_WITH_VIEWER
  granmix::cli::add_render_command(app, exit_status);
  granmix::cli::add_figures_command(app, exit_status);
  granmix::cli::add_export_command(app, exit_status);
#endif
  if (argc > 1 && argv[1][0] != '-') {  // "granmix foo": name the commands there are
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      found = found || sub->get_name() == argv[1];
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      granmix::cli::print_error("unknown command '" + std::string(argv[1]) + "' (the commands: " + known + ")");
      return granmix::cli::kExitBadInput;
    }
  }
  if (const std::optional<int> status = granmix::cli::parse_command_line(app, argc, argv)) return *status;
  return exit_status;
}
