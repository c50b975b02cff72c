// Output files that appear complete or not at all.
//
// A writer creates its file under a temporary name in the same directory
// ("OUT.h5.partial-<pid>") and renames it to the final name only when
// everything has been written (rename within one directory is atomic on
// POSIX). A run that fails or is interrupted leaves either nothing or a
// ".partial-<pid>" file, never a file at the final path that looks finished;
// an existing file at the final path is replaced only on success.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace granmix::io {

// A problem with an output path or with writing an output file.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& what) : std::runtime_error(what) {}
};

// Checks up front, before any simulating, that `out` can be written: its
// directory exists, is a directory and accepts new files, and `out` is not
// itself a directory. Throws OutputError, e.g.
//   "cannot write output 'x/y.h5': directory 'x' does not exist".
void check_output_writable(const std::filesystem::path& out);
// The same checks without the trial file in the directory (a stat or two): for
// outputs written many times a second, such as a render's frames.
void check_output_path(const std::filesystem::path& out);

// Creates `dir` (and parents). Throws OutputError naming it.
void make_output_dir(const std::filesystem::path& dir);

// An output directory made for one command (render's frames, export's
// files): created with its parents like make_output_dir; when it goes out of
// scope, the directories it created are removed again if they are still
// empty, so a command that fails before writing leaves no folder behind.
class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

 private:
  std::vector<std::filesystem::path> created_;  // the deepest first
};

// A whole file (a config, an index, a checkpoint's bytes), written through an
// AtomicFile after check_output_writable(out). Throws OutputError naming `out`
// when it cannot be written in full.
void write_text_atomically(const std::filesystem::path& out, std::string_view text);

// What an AtomicFile's temporary name adds to the final one, before the pid:
// "OUT.h5" is written as "OUT.h5.partial-<pid>".
inline constexpr std::string_view kTemporaryMark = ".partial-";
// The start of the trial file's name that check_output_writable creates and
// removes in the output's directory.
inline constexpr std::string_view kWriteProbePrefix = ".granmix-write-test-";

// Is process `pid` running on this machine? (kill(pid, 0): only "no such
// process" says no; a process of another user counts as running.)
bool process_running(long pid);

// Removes the temporary files "OUT.partial-<pid>" that an AtomicFile for
// `final_path` left when its process was killed (SIGKILL, a power cut): those
// whose process <pid> is no longer running on this machine. A file of a
// process still running is kept. Returns the paths removed, for a note.
std::vector<std::filesystem::path> remove_stale_temporaries(const std::filesystem::path& final_path);

class AtomicFile;
// The same into `file`'s temporary path, left for the caller to commit.
void write_text(const AtomicFile& file, std::string_view text);

class AtomicFile {
 public:
  // Chooses the temporary path; creates nothing yet (the writer creates the
  // file at temp_path()). Any stale file at the temporary path is removed.
  explicit AtomicFile(std::filesystem::path final_path);
  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  bool committed() const { return committed_; }

  // Flushes the temporary file to disk and renames it to the final path.
  // The file must be closed by its writer first. Throws OutputError.
  // Sync::no renames without flushing: still never a half file under the
  // final name when the program is killed, only not durable through a power
  // cut (for a render's frames, which a rerun makes again).
  enum class Sync { yes, no };
  void commit(Sync sync = Sync::yes);
  // Removes the temporary file now (no-op when committed).
  void discard() noexcept;

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace granmix::io
