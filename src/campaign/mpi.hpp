// Campaigns over MPI (mpi_runner.cpp, built with GRANMIX_WITH_MPI).
//
// Every rank loads the same plan; rank 0 locks and prepares the directory,
// then hands out runs one at a time to whichever rank asks (dynamic
// scheduling: ranks that finish early take more), runs `--jobs` (default 1)
// runs itself in worker threads meanwhile, and aggregates at the end. Each
// rank writes its own run files and checkpoints, so DIR must be on a file
// system every rank sees. Only each rank's main thread calls MPI
// (MPI_THREAD_FUNNELED); the runs themselves are single-threaded as always.
//
// Messages (tags): a rank's request for a run (its answer: a run index, or
// -1 for "no more"), a finished run's result, progress fractions, and "bye"
// when the rank has no thread left.
#pragma once

#include "campaign/campaign.hpp"

namespace granmix::campaign {

// Whether this build can run over MPI.
bool mpi_available();

// The whole campaign over MPI (MPI_Init to MPI_Finalize). Returns this
// rank's exit status.
int run_campaign_mpi(const CampaignOptions& options);

}  // namespace granmix::campaign
