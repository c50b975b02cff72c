// The summary of a run that `granmix run` prints at its end and `granmix info`
// prints again from the run's file.
#pragma once

#include <string>

#include "io/h5_writer.hpp"

namespace granmix::cli {

// The summary of `out` on stdout; `path` is the file it names as the output.
void print_run_summary(const io::RunOutput& out, const std::string& path);

}  // namespace granmix::cli
