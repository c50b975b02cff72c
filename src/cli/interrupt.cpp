// SIGINT and SIGTERM handling. See interrupt.hpp.
#include "cli/interrupt.hpp"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <ctime>
#include <string>

#include "cli/errors.hpp"

namespace granmix::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<long long> g_first_stop_ns{0};
// The whole line for a second signal, made before the handler is installed
// (the handler may only call async-signal-safe functions: write(2), not printf).
std::string g_second_line;
std::atomic<bool> g_second_ends{false};

constexpr long long kSameRequestNs = 50'000'000;  // 50 ms; a person pressing Ctrl-C twice is far slower

long long monotonic_ns() {  // clock_gettime is async-signal-safe
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<long long>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

extern "C" void on_stop_signal(int sig) {
  const long long now = monotonic_ns();
  if (g_stop.load()) {
    if (!g_second_ends.load() || same_stop_request(g_first_stop_ns.load(), now)) return;
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, g_second_line.data(), g_second_line.size());
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_first_stop_ns.store(now);
  g_stop.store(true);
}

}  // namespace

bool same_stop_request(long long first_ns, long long now_ns) { return now_ns - first_ns < kSameRequestNs; }

void stop_on_interrupt(const char* second_note) {
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<long long>::is_always_lock_free);
  if (second_note) g_second_line = "\n" + program_name() + ": error: " + second_note + "\n";
  g_second_ends.store(second_note != nullptr);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

StopSignalsBlocked::StopSignalsBlocked() {
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, &previous_);
}

StopSignalsBlocked::~StopSignalsBlocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }

bool interrupted() { return g_stop.load(); }

const std::atomic<bool>& interrupt_flag() { return g_stop; }

}  // namespace granmix::cli
