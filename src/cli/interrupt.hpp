// Ctrl-C and SIGTERM as a request to stop: a flag that a command reads
// between steps, so that it stops cleanly (a checkpoint saved, no output
// that looks complete).
#pragma once

#include <atomic>
#include <csignal>

namespace granmix::cli {

// From now on SIGINT and SIGTERM only set the flag. With `second_note`, a
// second signal ends the process at once by that signal, after "<program>: error: <second_note>" on stderr;
// the same signal delivered twice within 50 ms (GNU timeout(1) signals its
// child and then the child's process group) counts once. Without, a second
// signal is the same request again.
void stop_on_interrupt(const char* second_note = nullptr);

// Whether a stop signal at `now_ns` repeats the request of the first one, at
// `first_ns` (CLOCK_MONOTONIC nanoseconds): less than 50 ms later.
bool same_stop_request(long long first_ns, long long now_ns);

// While one exists, SIGINT and SIGTERM are blocked in the calling thread, so
// the threads it starts inherit a mask without them and every stop signal
// goes to the thread that made it: the two deliveries of a double signal
// then run its handler one after the other, never one on a worker thread
// while the other waits to be scheduled (which under load could put them
// more than 50 ms apart). The destructor restores the caller's mask.
class StopSignalsBlocked {
 public:
  StopSignalsBlocked();
  ~StopSignalsBlocked();
  StopSignalsBlocked(const StopSignalsBlocked&) = delete;
  StopSignalsBlocked& operator=(const StopSignalsBlocked&) = delete;

 private:
  sigset_t previous_;
};

// Whether a stop was requested.
bool interrupted();
const std::atomic<bool>& interrupt_flag();

}  // namespace granmix::cli
