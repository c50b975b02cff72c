// What the live viewer reads and writes, done for it by the program that runs
// it (granmix-viewer hands it src/viewer_io's IoLiveFiles): the viewer knows
// no file format and no way of writing safely, only what it asks for. Every
// member throws std::runtime_error with a message naming the file and what is
// wrong with it. write_run is called on the engine's thread, the rest on the
// UI thread; an implementation keeps no state between calls.
#pragma once

#include <filesystem>
#include <string>

#include "granmix/simulation.hpp"
#include "granmix/spec.hpp"

namespace granmix::viewer {

class LiveFiles {
 public:
  virtual ~LiveFiles() = default;

  struct Config {
    Spec spec;
    std::string text;  // the config as resolved (canonical TOML), saved with a run
  };
  // A config file, with the checks of `granmix run`.
  virtual Config load_config(const std::filesystem::path& file) const = 0;
  // A spec as a config file's text, under a comment line (`comment` starts
  // with "#"; empty: none).
  virtual std::string config_text(const Spec& spec, const std::string& comment) const = 0;
  // Writes `bytes` to `file` under a temporary name and renames it when
  // complete: a killed program never leaves half a file under the name.
  virtual void write_file(const std::filesystem::path& file, const std::string& bytes) const = 0;
  // Makes a directory for output (and its parents).
  virtual void make_directory(const std::filesystem::path& dir) const = 0;
  // The run so far, in `granmix run`'s HDF5 format, with its current state
  // as the last snapshot; `config_text` is what the run started from and
  // `wall_seconds` the time spent advancing it.
  virtual void write_run(const std::filesystem::path& file, const Simulation& sim, const std::string& config_text,
                         double wall_seconds) const = 0;
};

}  // namespace granmix::viewer
