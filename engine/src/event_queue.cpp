#include "event_queue.hpp"

#include <limits>
#include <stdexcept>

namespace granmix {

void HeapQueue::reset(std::size_t n) {
  heap_.resize(n);
  position_.resize(n);
  for (std::size_t i = 0; i < n; ++i) place(i, {std::numeric_limits<double>::infinity(), static_cast<std::uint32_t>(i)});
}

void HeapQueue::update(std::uint32_t id, double time) {
  const std::size_t slot = position_[id];
  const double old = heap_[slot].time;
  heap_[slot].time = time;
  if (time < old) {
    sift_up(slot);
  } else {
    sift_down(slot);
  }
}

void HeapQueue::sift_up(std::size_t slot) {
  const Entry moving = heap_[slot];
  while (slot > 0) {
    const std::size_t parent = (slot - 1) / 4;
    if (!(moving.time < heap_[parent].time)) break;
    place(slot, heap_[parent]);
    slot = parent;
  }
  place(slot, moving);
}

void HeapQueue::sift_down(std::size_t slot) {
  const Entry moving = heap_[slot];
  const std::size_t n = heap_.size();
  for (;;) {
    const std::size_t first = 4 * slot + 1;
    if (first >= n) break;
    const std::size_t last = std::min(first + 4, n);
    std::size_t best = first;
    for (std::size_t c = first + 1; c < last; ++c) {
      if (heap_[c].time < heap_[best].time) best = c;
    }
    if (!(heap_[best].time < moving.time)) break;
    place(slot, heap_[best]);
    slot = best;
  }
  place(slot, moving);
}

std::size_t HeapQueue::memory_bytes() const {
  return heap_.capacity() * sizeof(Entry) + position_.capacity() * sizeof(std::uint32_t);
}

std::vector<std::string> event_queue_kinds() { return {"heap"}; }

std::unique_ptr<EventQueue> make_event_queue(const std::string& kind) {
  if (kind == "heap") return std::make_unique<HeapQueue>();
  std::string valid;
  for (const auto& k : event_queue_kinds()) valid += (valid.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown event queue '" + kind + "' (valid: " + valid + ")");
}

}  // namespace granmix
