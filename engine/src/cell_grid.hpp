// The neighbour grid: the box cut into cells at least one diameter wide, each
// holding a singly linked list of its particles. A particle can only touch
// particles in its own and the 26 adjacent cells; when it crosses into a new
// cell, only the 9 cells of the far face are new.
//
// A particle's cell is kept as packed coordinates (Cell), so that the hot
// loop never divides to find a cell's neighbours: the neighbour of every
// coordinate at offset -1, 0, +1 along each axis, with its periodic image
// shift, is tabulated once (Step).
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "serialize.hpp"

namespace granmix {

// Cell coordinates packed in 32 bits: x in bits 0-10, y in 11-21, z in 22-31.
using Cell = std::uint32_t;

class CellGrid {
 public:
  static constexpr std::int32_t kEmpty = -1;
  static constexpr std::array<int, 3> kMaxCount{2047, 2047, 1023};  // what the packing holds

  // One neighbour coordinate along an axis: `part` is its contribution to the
  // linear cell index (coordinate x stride), or -1 beyond a wall; `shift` the
  // periodic image shift to add to positions of particles there.
  struct Step {
    std::int32_t part;
    std::int32_t coord;
    double shift;
  };

  // `origin` is the lowest corner, `extent` the edges; `target` the wished
  // cell edge (cells are at least that wide, except that a periodic axis
  // always gets 3 or more: fewer would put one cell twice into a
  // neighbourhood; the caller checks that they are still wide enough).
  CellGrid() = default;
  CellGrid(std::array<double, 3> origin, std::array<double, 3> extent, std::array<bool, 3> periodic,
           double target, std::size_t particles)
      : origin_(origin), extent_(extent), periodic_(periodic) {
    for (int d = 0; d < 3; ++d) {
      count_[d] = std::clamp(static_cast<int>(std::floor(extent[d] / target)), periodic[d] ? 3 : 1, kMaxCount[d]);
      width_[d] = extent[d] / count_[d];
      inv_width_[d] = 1.0 / width_[d];
    }
    stride_ = {1, count_[0], count_[0] * count_[1]};
    for (int d = 0; d < 3; ++d) tabulate(d);
    head_.assign(static_cast<std::size_t>(count_[0]) * count_[1] * count_[2], kEmpty);
    next_.assign(particles, kEmpty);
  }

  static Cell pack(int x, int y, int z) {
    return static_cast<Cell>(x) | (static_cast<Cell>(y) << 11) | (static_cast<Cell>(z) << 22);
  }
  static int coord(Cell c, int axis) {
    return static_cast<int>((c >> (11 * axis)) & (axis == 2 ? 0x3ffu : 0x7ffu));
  }
  static Cell with_coord(Cell c, int axis, int value) {
    const Cell mask = (axis == 2 ? 0x3ffu : 0x7ffu) << (11 * axis);
    return (c & ~mask) | (static_cast<Cell>(value) << (11 * axis));
  }
  std::array<int, 3> coords(Cell c) const { return {coord(c, 0), coord(c, 1), coord(c, 2)}; }
  std::uint32_t index(Cell c) const {
    return static_cast<std::uint32_t>(coord(c, 0) + stride_[1] * coord(c, 1) + stride_[2] * coord(c, 2));
  }

  Cell cell_of(const double* r) const {
    int c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = static_cast<int>(std::floor((r[d] - origin_[d]) * inv_width_[d]));
      c[d] = std::min(std::max(c[d], 0), count_[d] - 1);
    }
    return pack(c[0], c[1], c[2]);
  }
  // Faces of the cells along an axis: cell c spans [face(c), face(c + 1)];
  // the last face is the box edge exactly.
  double lower(int axis, int c) const { return faces_[axis][c]; }
  double upper(int axis, int c) const { return faces_[axis][c + 1]; }
  // upper(axis, c) when `up`, else lower(axis, c): an index, not a branch.
  double face_ahead(int axis, int c, bool up) const { return faces_[axis][c + up]; }
  // Neighbour of coordinate c along `axis` at offset -1, 0 or +1.
  const Step& step(int axis, int c, int offset) const { return steps_[axis][3 * c + offset + 1]; }
  // The three steps of coordinate c (offsets -1, 0, +1).
  const Step* steps(int axis, int c) const { return &steps_[axis][3 * c]; }

  void insert(std::uint32_t i, Cell cell) {
    const std::uint32_t at = index(cell);
    next_[i] = head_[at];
    head_[at] = static_cast<std::int32_t>(i);
  }
  // A cell holds about 0.4 particles at the default edge, so finding the
  // predecessor by walking from the head touches fewer cache lines than a
  // back link would (the back links of both list neighbours). i must be in
  // the cell's list.
  void remove(std::uint32_t i, Cell cell) {
    std::int32_t* link = &head_[index(cell)];
    while (*link != static_cast<std::int32_t>(i)) {
      assert(*link != kEmpty && "CellGrid::remove: particle not in its cell's list");
      link = &next_[static_cast<std::uint32_t>(*link)];
    }
    *link = next_[i];
  }
  void save(ArchiveWriter& out) const {
    out.put(head_);
    out.put(next_);
  }
  // The grid's shape comes from the model; the archive must fit it.
  void load(ArchiveReader& in) {
    const std::size_t cells = head_.size(), particles = next_.size();
    in.get(head_);
    in.get(next_);
    if (head_.size() != cells || next_.size() != particles)
      throw std::runtime_error("checkpoint's cell grid does not fit the model (cells or particles differ)");
  }
  void clear() { std::fill(head_.begin(), head_.end(), kEmpty); }
  std::int32_t first(std::uint32_t cell_index) const { return head_[cell_index]; }
  std::int32_t next(std::uint32_t i) const { return next_[i]; }
  void prefetch_next(std::uint32_t i) const { __builtin_prefetch(&next_[i]); }

  const std::array<int, 3>& count() const { return count_; }
  const std::array<double, 3>& width() const { return width_; }
  const std::array<double, 3>& origin() const { return origin_; }
  const std::array<double, 3>& extent() const { return extent_; }
  bool periodic(int axis) const { return periodic_[axis]; }
  std::size_t cells() const { return head_.size(); }
  std::size_t memory_bytes() const {
    return (head_.capacity() + next_.capacity()) * sizeof(std::int32_t);
  }

 private:
  void tabulate(int axis) {
    const int n = count_[axis];
    faces_[axis].resize(static_cast<std::size_t>(n) + 1);
    for (int c = 0; c < n; ++c) faces_[axis][c] = origin_[axis] + c * width_[axis];
    faces_[axis][n] = origin_[axis] + extent_[axis];
    steps_[axis].resize(3 * static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
      for (int offset = -1; offset <= 1; ++offset) {
        int out = c + offset;
        double shift = 0.0;
        bool inside = true;
        if (out < 0) {
          inside = periodic_[axis];
          out += n;
          shift = -extent_[axis];
        } else if (out >= n) {
          inside = periodic_[axis];
          out -= n;
          shift = extent_[axis];
        }
        steps_[axis][3 * c + offset + 1] =
            inside ? Step{out * stride_[axis], out, shift} : Step{-1, -1, 0.0};
      }
    }
  }

  std::array<double, 3> origin_{}, extent_{}, width_{}, inv_width_{};
  std::array<bool, 3> periodic_{};
  std::array<int, 3> count_{1, 1, 1};
  std::array<int, 3> stride_{1, 1, 1};
  std::array<std::vector<double>, 3> faces_;
  std::array<std::vector<Step>, 3> steps_;
  std::vector<std::int32_t> head_, next_;
};

}  // namespace granmix
