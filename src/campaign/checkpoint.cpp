// Checkpoint files. See checkpoint.hpp.
#include "campaign/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include "io/atomic_file.hpp"

namespace granmix::campaign {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[] = "GRANMIX-CKPT-1\n";
constexpr std::size_t kMagicSize = sizeof kMagic - 1;

std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

template <class T>
void put(std::vector<std::uint8_t>& out, const T& v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof v);
}

void put_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t n) {
  put<std::uint64_t>(out, n);
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + n);
}

class Reader {
 public:
  Reader(const std::vector<std::uint8_t>& b, std::string file) : b_(b), file_(std::move(file)) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::vector<std::uint8_t> bytes() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::vector<std::uint8_t> v(b_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                b_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
    return v;
  }
  std::size_t pos() const { return pos_; }

 private:
  void need(std::uint64_t n) const {
    if (n > b_.size() - pos_) throw CheckpointError("checkpoint '" + file_ + "' is truncated");
  }
  const std::vector<std::uint8_t>& b_;
  std::string file_;
  std::size_t pos_ = 0;
};

}  // namespace

void write_checkpoint(const fs::path& file, const Checkpoint& c) {
  std::vector<std::uint8_t> b;
  b.reserve(c.engine.size() + c.config.size() + 64);
  b.insert(b.end(), kMagic, kMagic + kMagicSize);
  put_bytes(b, c.config.data(), c.config.size());
  put<double>(b, c.wall_seconds);
  put<double>(b, c.tau);
  put_bytes(b, c.engine.data(), c.engine.size());
  put<std::uint64_t>(b, fnv1a(b.data(), b.size()));

  io::write_text_atomically(file, std::string_view(reinterpret_cast<const char*>(b.data()), b.size()));
}

Checkpoint read_checkpoint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError("cannot open checkpoint '" + file.string() + "'");
  const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() < kMagicSize + 8 || std::memcmp(b.data(), kMagic, kMagicSize) != 0)
    throw CheckpointError("'" + file.string() + "' is not a granmix checkpoint");
  std::uint64_t stored;
  std::memcpy(&stored, b.data() + b.size() - 8, 8);
  if (fnv1a(b.data(), b.size() - 8) != stored)
    throw CheckpointError("checkpoint '" + file.string() + "' is corrupt (checksum mismatch)");
  Reader r(b, file.string());
  for (std::size_t i = 0; i < kMagicSize; ++i) r.get<char>();
  Checkpoint c;
  const auto config = r.bytes();
  c.config.assign(config.begin(), config.end());
  c.wall_seconds = r.get<double>();
  c.tau = r.get<double>();
  c.engine = r.bytes();
  if (r.pos() != b.size() - 8) throw CheckpointError("checkpoint '" + file.string() + "' has trailing data");
  return c;
}

}  // namespace granmix::campaign
