// The neighbour grid: the box cut into cells at least one diameter wide, each
// holding a doubly linked list of its particles. A particle can only touch
// particles in its own and the 26 adjacent cells; when it crosses into a new
// cell, only the 9 cells of the far face are new.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "serialize.hpp"

namespace granmix {

class CellGrid {
 public:
  static constexpr std::int32_t kEmpty = -1;

  // `origin` is the lowest corner, `extent` the edges; `target` the wished
  // cell edge (cells are at least that wide). Periodic axes need 3 cells.
  CellGrid() = default;
  CellGrid(std::array<double, 3> origin, std::array<double, 3> extent, std::array<bool, 3> periodic,
           double target, std::size_t particles)
      : origin_(origin), extent_(extent), periodic_(periodic) {
    for (int d = 0; d < 3; ++d) {
      count_[d] = std::max(1, static_cast<int>(std::floor(extent[d] / target)));
      width_[d] = extent[d] / count_[d];
      inv_width_[d] = 1.0 / width_[d];
    }
    head_.assign(static_cast<std::size_t>(count_[0]) * count_[1] * count_[2], kEmpty);
    next_.assign(particles, kEmpty);
    prev_.assign(particles, kEmpty);
  }

  std::uint32_t cell_of(const double* r) const {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d) {
      c[d] = static_cast<int>(std::floor((r[d] - origin_[d]) * inv_width_[d]));
      c[d] = std::min(std::max(c[d], 0), count_[d] - 1);
    }
    return index(c);
  }
  std::uint32_t index(const std::array<int, 3>& c) const {
    return static_cast<std::uint32_t>((c[2] * count_[1] + c[1]) * count_[0] + c[0]);
  }
  std::array<int, 3> coords(std::uint32_t cell) const {
    const int x = static_cast<int>(cell % count_[0]);
    const int rest = static_cast<int>(cell / count_[0]);
    return {x, rest % count_[1], rest / count_[1]};
  }
  double lower(int axis, int c) const { return origin_[axis] + c * width_[axis]; }
  double upper(int axis, int c) const { return c + 1 == count_[axis] ? origin_[axis] + extent_[axis] : lower(axis, c + 1); }

  // The neighbour of `c` along `axis` at `offset` (-1, 0, 1 or 2); false if it
  // lies outside a wall. `shift` receives the periodic image shift to add to
  // positions of particles in that cell.
  bool neighbour(int axis, int c, int offset, int& out, double& shift) const {
    out = c + offset;
    shift = 0.0;
    if (out < 0) {
      if (!periodic_[axis]) return false;
      out += count_[axis];
      shift = -extent_[axis];
    } else if (out >= count_[axis]) {
      if (!periodic_[axis]) return false;
      out -= count_[axis];
      shift = extent_[axis];
    }
    return true;
  }

  void insert(std::uint32_t i, std::uint32_t cell) {
    const std::int32_t first = head_[cell];
    next_[i] = first;
    prev_[i] = kEmpty;
    if (first != kEmpty) prev_[first] = static_cast<std::int32_t>(i);
    head_[cell] = static_cast<std::int32_t>(i);
  }
  void remove(std::uint32_t i, std::uint32_t cell) {
    const std::int32_t p = prev_[i], n = next_[i];
    if (p != kEmpty) next_[p] = n; else head_[cell] = n;
    if (n != kEmpty) prev_[n] = p;
  }
  void save(ArchiveWriter& out) const {
    out.put(head_);
    out.put(next_);
    out.put(prev_);
  }
  void load(ArchiveReader& in) {
    in.get(head_);
    in.get(next_);
    in.get(prev_);
  }
  void clear() { std::fill(head_.begin(), head_.end(), kEmpty); }
  std::int32_t first(std::uint32_t cell) const { return head_[cell]; }
  std::int32_t next(std::uint32_t i) const { return next_[i]; }
  void prefetch_next(std::uint32_t i) const { __builtin_prefetch(&next_[i]); }

  const std::array<int, 3>& count() const { return count_; }
  const std::array<double, 3>& width() const { return width_; }
  const std::array<double, 3>& origin() const { return origin_; }
  const std::array<double, 3>& extent() const { return extent_; }
  bool periodic(int axis) const { return periodic_[axis]; }
  std::size_t cells() const { return head_.size(); }
  std::size_t memory_bytes() const {
    return (head_.capacity() + next_.capacity() + prev_.capacity()) * sizeof(std::int32_t);
  }

 private:
  std::array<double, 3> origin_{}, extent_{}, width_{}, inv_width_{};
  std::array<bool, 3> periodic_{};
  std::array<int, 3> count_{1, 1, 1};
  std::vector<std::int32_t> head_, next_, prev_;
};

}  // namespace granmix
