#include "viewer_io/io_live_files.hpp"

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/h5_writer.hpp"

namespace granmix::viewer_io {

viewer::LiveFiles::Config IoLiveFiles::load_config(const std::filesystem::path& file) const {
  io::Config c = io::load_config(file.string());
  return {std::move(c.spec), std::move(c.resolved_toml)};
}

std::string IoLiveFiles::config_text(const Spec& spec, const std::string& comment) const {
  return io::to_toml(spec, comment);
}

void IoLiveFiles::write_file(const std::filesystem::path& file, const std::string& bytes) const {
  io::write_text_atomically(file, bytes);
}

void IoLiveFiles::make_directory(const std::filesystem::path& dir) const { io::make_output_dir(dir); }

void IoLiveFiles::write_run(const std::filesystem::path& file, const Simulation& sim, const std::string& config_text,
                            double wall_seconds) const {
  io::RunOutput out = io::make_run_output(sim, config_text, wall_seconds);
  if (out.snapshots.empty() || out.snapshots.back().tau != sim.tau()) out.snapshots.push_back(sim.snapshot());
  io::write_run(file, out);
}

}  // namespace granmix::viewer_io
