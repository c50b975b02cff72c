#include "campaign/resume.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <system_error>

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/h5_writer.hpp"

namespace granmix::campaign {

namespace fs = std::filesystem;

namespace {

bool complete(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  try {
    return io::is_complete(file);
  } catch (const io::OutputError&) {
    return false;  // not HDF5, truncated: redo
  }
}

bool is_temporary(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.find(io::kTemporaryMark) != std::string::npos || name.starts_with(io::kWriteProbePrefix);
}

void remove_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_temporary(it->path())) fs::remove(it->path(), ec);
  }
}

}  // namespace

std::vector<RunState> scan_runs(const Plan& plan) {
  std::vector<RunState> state(plan.runs.size(), RunState::todo);
  std::vector<std::string> problems;
  std::error_code ec;
  for (const RunPlan& run : plan.runs) {
    if (complete(run.file)) {
      std::string found;
      try {
        const std::string text = io::read_config_text(run.file);
        found = canonical_config(io::load_config_string(text, {}, run.file.string()).spec);
      } catch (const std::exception& e) {
        problems.push_back(run.file.string() + ": a complete run file whose config cannot be read (" + e.what() + ")");
        continue;
      }
      if (found != canonical_config(run.config.spec)) {
        // Name the first line that differs.
        std::istringstream a(found), b(canonical_config(run.config.spec));
        std::string la, lb;
        while (std::getline(a, la) && std::getline(b, lb) && la == lb) {
        }
        problems.push_back(run.file.string() + ": made with a different config (it has '" + la + "', this campaign '" +
                           lb + "')");
        continue;
      }
      state[run.index] = RunState::done;
    } else if (fs::exists(run.checkpoint, ec)) {
      state[run.index] = RunState::checkpointed;
    }
  }
  if (!problems.empty()) {
    problems.push_back("the directory " + plan.dir.string() +
                       " holds runs of a different campaign: choose another -o directory, or remove those files");
    throw CampaignError(problems);
  }
  return state;
}

void prepare_directory(const Plan& plan, const std::vector<RunState>& state) {
  std::error_code ec;
  fs::create_directories(plan.dir / "runs", ec);
  if (ec) throw CampaignError({"cannot create " + (plan.dir / "runs").string() + ": " + ec.message()});
  for (const GridPoint& p : plan.points) {
    const fs::path d = plan.dir / "runs" / p.label;
    fs::create_directories(d, ec);
    if (ec) throw CampaignError({"cannot create " + d.string() + ": " + ec.message()});
    remove_temporaries(d);
  }
  remove_temporaries(plan.dir);
  for (const RunPlan& run : plan.runs)
    if (state.at(run.index) == RunState::done) fs::remove(run.checkpoint, ec);
  const fs::path toml = plan.dir / "campaign.toml";
  try {
    io::write_text_atomically(toml, plan.campaign_toml());
  } catch (const io::OutputError& e) {
    throw CampaignError({e.what()});
  }
}

namespace {
// The lock file's text: who took the lock last.
std::string read_holder(int fd) {
  std::string holder;
  char buf[256] = {};
  if (::pread(fd, buf, sizeof buf - 1, 0) > 0) holder = buf;
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
  return holder;
}
}  // namespace

// Without taking the lock (even for a moment: a campaign starting then
// would find it taken): the holder the file names, if that process runs.
// A holder on another host cannot be asked and counts as running.
std::string lock_holder(const fs::path& dir) {
  const int fd = ::open((dir / ".campaign.lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  const std::string holder = read_holder(fd);
  ::close(fd);
  long pid = 0;
  char host[256] = {}, here[256] = {};
  if (std::sscanf(holder.c_str(), "pid %ld on %255s", &pid, host) != 2 || pid <= 0) return {};
  ::gethostname(here, sizeof here - 1);
  if (std::string(host) != here) return holder;
  return io::process_running(pid) ? holder : std::string();
}

DirectoryLock::DirectoryLock(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw CampaignError({"cannot create the output directory " + dir.string() + ": " + ec.message()});
  if (!fs::is_directory(dir, ec)) throw CampaignError({"the output " + dir.string() + " is not a directory"});
  const fs::path lock = dir / ".campaign.lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw CampaignError({"cannot write in the output directory " + dir.string() + ": " + std::strerror(errno)});
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw CampaignError({"another campaign is running in " + dir.string() +
                           (holder.empty() ? "" : " (" + holder + ")") + "; wait for it or use another -o directory"});
    throw CampaignError({"cannot lock " + lock.string() + ": " + std::strerror(err)});
  }
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string who = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, who.data(), who.size(), 0);
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  [[maybe_unused]] const int cleared = ::ftruncate(fd_, 0);  // no holder named once released
  ::close(fd_);  // releases the lock
}

}  // namespace granmix::campaign
