// A minimal binary archive for checkpoints: trivially copyable values and
// vectors of them, appended to or read from a byte buffer in order. The
// format is this build's memory layout (a checkpoint is for resuming on the
// same kind of machine, not for archiving); a header guards against mixing.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace granmix {

class ArchiveWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
    bytes_.insert(bytes_.end(), p, p + values.size() * sizeof(T));
  }
  void put(const std::string& s) { put(std::vector<char>(s.begin(), s.end())); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

  // The symmetric interface: one transfer() function per type serves both
  // directions (a reader's field() reads into the same member a writer's
  // field() writes from), so save and load can never drift apart.
  template <class T>
  void field(const T& value) { put(value); }
  template <class T, class F>
  void sequence(const std::vector<T>& values, F&& each) {
    put<std::uint64_t>(values.size());
    for (const T& v : values) each(const_cast<T&>(v));
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

class ArchiveReader {
 public:
  explicit ArchiveReader(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  template <class T>
  void get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <class T>
  void get(std::vector<T>& values) {
    std::uint64_t n = 0;
    get(n);
    need(n * sizeof(T));
    values.resize(n);
    std::memcpy(values.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void get(std::string& s) {
    std::vector<char> chars;
    get(chars);
    s.assign(chars.begin(), chars.end());
  }
  bool done() const { return at_ == bytes_.size(); }

  template <class T>
  void field(T& value) { get(value); }
  template <class T, class F>
  void sequence(std::vector<T>& values, F&& each) {
    std::uint64_t n = 0;
    get(n);
    if (n > bytes_.size()) throw std::runtime_error("checkpoint is damaged");
    values.resize(n);
    for (T& v : values) each(v);
  }

 private:
  void need(std::uint64_t n) const {
    if (at_ + n > bytes_.size()) throw std::runtime_error("checkpoint is truncated");
  }
  const std::vector<std::uint8_t>& bytes_;
  std::size_t at_ = 0;
};

}  // namespace granmix
