// One job at a time on a thread of its own: the sampler measures a sample
// there while the event loop goes on (Sampler).
#pragma once

#include <pthread.h>
#include <signal.h>

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace granmix {

class BackgroundJob {
 public:
  // The thread takes no asynchronous signals (they stay with the threads
  // the program made: its stop handlers' rule).
  BackgroundJob() {
    sigset_t all, before;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &before);
    try {
      thread_ = std::thread([this] { serve(); });
    } catch (...) {
      pthread_sigmask(SIG_SETMASK, &before, nullptr);
      throw;
    }
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
  }
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  // Finishes the job under way, then stops the thread.
  ~BackgroundJob() {
    {
      std::unique_lock lock(mutex_);
      idle_.wait(lock, [this] { return !job_; });
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }

  // Starts `job` once the previous one has finished.
  void start(std::function<void()> job) {
    {
      std::unique_lock lock(mutex_);
      idle_.wait(lock, [this] { return !job_; });
      job_ = std::move(job);
    }
    wake_.notify_one();
  }

  // Blocks until no job is under way; rethrows the first error a job threw
  // since the last wait.
  void wait() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return !job_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void serve() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || job_; });
      if (!job_) return;  // stopped
      lock.unlock();
      std::exception_ptr error;
      try {
        job_();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      job_ = nullptr;
      if (!error_) error_ = error;
      idle_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::function<void()> job_;  // the job under way; empty when idle
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace granmix
