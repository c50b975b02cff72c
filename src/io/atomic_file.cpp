// Write-to-temporary-then-rename. See atomic_file.hpp.
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/vfs.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace granmix::io {

namespace fs = std::filesystem;

namespace {

fs::path directory_of(const fs::path& p) {
  fs::path dir = p.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

// (Appending to a std::string, not prepending a literal: GCC 12 warns about
// the latter with a false -Wrestrict, GCC bug 105329.)
std::string quoted(const fs::path& p) { return std::string("'").append(p.string()).append("'"); }

// The pid of a temporary "<final name>.partial-<pid>" of `final_name`, or 0.
pid_t temporary_owner(const std::string& name, const std::string& final_name) {
  const std::string prefix = final_name + std::string(kTemporaryMark);
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return 0;
  pid_t pid = 0;
  for (std::size_t i = prefix.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || pid > 100'000'000) return 0;
    pid = pid * 10 + (name[i] - '0');
  }
  return pid;
}

}  // namespace

bool process_running(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH; }

std::vector<fs::path> remove_stale_temporaries(const fs::path& final_path) {
  std::vector<fs::path> removed;
  const std::string final_name = final_path.filename().string();
  std::error_code ec;
  for (fs::directory_iterator it(directory_of(final_path), ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t owner = temporary_owner(it->path().filename().string(), final_name);
    if (owner <= 0 || owner == ::getpid() || process_running(owner)) continue;
    std::error_code rm;
    if (it->is_regular_file(rm) && fs::remove(it->path(), rm)) removed.push_back(it->path());
  }
  return removed;
}

void check_output_path(const fs::path& out) {
  const std::string head = "cannot write output " + quoted(out) + ": ";
  if (out.empty()) throw OutputError("no output file given");
  if (!out.has_filename() || out.filename() == "." || out.filename() == "..")
    throw OutputError(head + "it names a directory, not a file");
  const fs::path dir = directory_of(out);
  std::error_code ec;
  const fs::file_status ds = fs::status(dir, ec);
  if (!fs::exists(ds)) throw OutputError(head + "directory " + quoted(dir) + " does not exist");
  if (!fs::is_directory(ds)) throw OutputError(head + quoted(dir) + " is not a directory");
  const fs::file_status os = fs::status(out, ec);
  if (fs::is_directory(os)) throw OutputError(head + "it is a directory");
  if (fs::exists(os) && !fs::is_regular_file(os))
    throw OutputError(head + "it exists and is not a regular file");
}

namespace {
// Why directory `dir` refused a new file (errno `err`). The kernel's virtual
// file systems answer ENOENT although the directory exists, which strerror
// alone would tell as "No such file or directory".
std::string refusal(const fs::path& dir, int err) {
  struct statfs info {};
  if (::statfs(dir.c_str(), &info) == 0) {
    if (info.f_type == PROC_SUPER_MAGIC) return "is in the kernel's proc file system, which holds no ordinary files";
    if (info.f_type == SYSFS_MAGIC) return "is in the kernel's sysfs file system, which holds no ordinary files";
  }
  if (err == ENOENT) return "exists but does not accept new files (No such file or directory)";
  return std::string("is not writable (") + std::strerror(err) + ")";
}
}  // namespace

void check_output_writable(const fs::path& out) {
  check_output_path(out);
  const std::string head = "cannot write output " + quoted(out) + ": ";
  const fs::path dir = directory_of(out);

  // Permissions alone do not tell (root, read-only mounts): try to create a
  // file in the directory.
  const fs::path probe = dir / (std::string(kWriteProbePrefix) + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int err = errno;
    if (err != EEXIST) throw OutputError(head + "directory " + quoted(dir) + " " + refusal(dir, err));
  } else {
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

void make_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw OutputError("cannot create the output directory " + quoted(dir) + (ec ? ": " + ec.message() : std::string()));
}

OutputDir::OutputDir(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "out/" names out
  for (; !ec && !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  make_output_dir(dir);
}

OutputDir::~OutputDir() {
  std::error_code ec;
  for (const fs::path& p : created_)
    if (!fs::is_empty(p, ec) || ec || !fs::remove(p, ec)) break;  // kept: something was written there
}

AtomicFile::AtomicFile(fs::path final_path) : final_(std::move(final_path)) {
  temp_ = final_;
  temp_ += std::string(kTemporaryMark) + std::to_string(::getpid());
  std::error_code ec;
  fs::remove(temp_, ec);
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (committed_) return;
  std::error_code ec;
  fs::remove(temp_, ec);
}

void AtomicFile::commit(Sync sync) {
  if (committed_) return;
  if (sync == Sync::yes) {
    // Make the data durable before the name says it is complete.
    const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      throw OutputError("cannot finish output " + quoted(final_) + ": temporary file " + quoted(temp_) +
                        " is missing (" + std::strerror(errno) + ")");
    const bool synced = ::fsync(fd) == 0;
    const int sync_err = errno;
    ::close(fd);
    if (!synced && sync_err != EINVAL && sync_err != EROFS)
      throw OutputError("cannot finish output " + quoted(final_) + ": " + std::strerror(sync_err));
  }
  std::error_code ec;
  fs::rename(temp_, final_, ec);
  if (ec)
    throw OutputError("cannot finish output " + quoted(final_) + ": renaming " + quoted(temp_) +
                      " failed (" + ec.message() + ")");
  committed_ = true;
  if (sync == Sync::no) return;
  // Persist the rename itself (best effort).
  const int dfd = ::open(directory_of(final_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_text(const AtomicFile& file, std::string_view text) {
  std::ofstream f(file.temp_path(), std::ios::binary);
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();  // a full disk shows here
  if (!f) throw OutputError("cannot write '" + file.final_path().string() + "'");
}

void write_text_atomically(const fs::path& out, std::string_view text) {
  check_output_writable(out);
  AtomicFile file(out);
  write_text(file, text);
  file.commit();
}

}  // namespace granmix::io
