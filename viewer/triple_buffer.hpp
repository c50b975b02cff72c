// A lock-free triple buffer: one writer thread hands the newest value of T to
// one reader thread without either ever waiting for the other.
//
// Three slots. The writer owns one (back), the reader owns one (front), and the
// third (middle) is the hand-off. publish() swaps back and middle in one atomic
// exchange and marks the middle fresh; update() swaps front and middle when the
// middle is fresh. The writer may publish many times between two reads (the
// reader then sees only the newest value); the reader may read many times
// between two publishes (it keeps its value). The slots are never copied: after
// publish() the writer gets back whichever slot the reader left, so a writer
// that fills its slot incrementally must look at what that slot already holds.
//
// Release/acquire on the exchange makes every write to a slot before publish()
// visible to the reader after the update() that takes it.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace granmix::viewer {

template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // ---- writer thread ----
  // The slot being filled; the reader never touches it.
  T& back() { return slots_[back_]; }
  // Hands the back slot to the reader and takes the middle one for writing.
  void publish() {
    const std::uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndex;
  }
  // True when the reader has taken the last published value (or nothing was
  // ever published): a writer with an expensive value can wait for this to
  // publish at the reader's pace instead of faster.
  bool consumed() const { return (middle_.load(std::memory_order_acquire) & kFresh) == 0; }

  // ---- reader thread ----
  // Takes the newest published slot, if there is one newer than front().
  // Returns true when front() changed.
  bool update() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint32_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  // The reader's slot, stable until the next update().
  const T& front() const { return slots_[front_]; }
  T& front() { return slots_[front_]; }

 private:
  static constexpr std::uint32_t kIndex = 3;
  static constexpr std::uint32_t kFresh = 4;

  std::array<T, 3> slots_{};
  // Each index on its own cache line: writer and reader do not false-share.
  alignas(64) std::atomic<std::uint32_t> middle_{1};
  alignas(64) std::uint32_t back_ = 0;   // writer only
  alignas(64) std::uint32_t front_ = 2;  // reader only
};

}  // namespace granmix::viewer
