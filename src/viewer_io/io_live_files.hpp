// The live viewer's files (viewer/live_files.hpp) through src/io: configs
// with `granmix run`'s checks and canonical TOML, atomic writes, and the
// HDF5 run file of `granmix run`.
#pragma once

#include "live_files.hpp"

namespace granmix::viewer_io {

class IoLiveFiles final : public viewer::LiveFiles {
 public:
  Config load_config(const std::filesystem::path& file) const override;
  std::string config_text(const Spec& spec, const std::string& comment) const override;
  void write_file(const std::filesystem::path& file, const std::string& bytes) const override;
  void make_directory(const std::filesystem::path& dir) const override;
  void write_run(const std::filesystem::path& file, const Simulation& sim, const std::string& config_text,
                 double wall_seconds) const override;
};

}  // namespace granmix::viewer_io
