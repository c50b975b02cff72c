// Resuming a campaign: what is already done in DIR, and getting DIR ready.
//
// A run is done when its file DIR/runs/<label>/replica-<i>.h5 exists and is
// complete (io::is_complete; write_run writes it atomically, so a file at
// that name is complete unless something else put it there). A done run is
// kept as it is (never rewritten) provided it was made with the run's config;
// a complete file with another config is an error (the directory holds a
// different campaign). Any other run is redone, from its checkpoint
// DIR/runs/<label>/replica-<i>.ckpt when there is one.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "campaign/plan.hpp"

namespace granmix::campaign {

enum class RunState { todo, checkpointed, done };

// The state of every run of the plan (indexed like plan.runs). Throws
// CampaignError listing the complete run files whose config differs.
std::vector<RunState> scan_runs(const Plan& plan);

// Creates DIR and DIR/runs/<label> for every point, removes the temporary
// files a killed campaign left behind (*.partial-*) and the checkpoint of
// every run already done (`state` from scan_runs: a kill between writing a
// run's file and removing its checkpoint leaves both), and writes
// DIR/campaign.toml (atomically). Call while holding the DirectoryLock.
// Throws CampaignError.
void prepare_directory(const Plan& plan, const std::vector<RunState>& state);

// Who holds DIR's campaign lock ("pid 123 on host"), or empty when no
// campaign runs there. Creates nothing.
std::string lock_holder(const std::filesystem::path& dir);

// An exclusive lock on DIR (flock on DIR/.campaign.lock) for as long as the
// object lives, so that two campaigns do not write into one directory at
// once. Released by the kernel when the process dies (kill -9 included).
// flock may not be shared between the nodes of a network file system: there
// it only guards against two campaigns started from the same node.
class DirectoryLock {
 public:
  // Creates DIR if needed. Throws CampaignError when another process holds
  // the lock, naming it.
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace granmix::campaign
