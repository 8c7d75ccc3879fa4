#pragma once
// The processes of one run whose domain is split over ranks (MPI), as the engine uses them:
// messages of bytes between ranks, reductions and gathers. The MPI communicator is the one
// implementation; it is built when Talus is built with MPI (CMake finds Open MPI:
// TALUS_WITH_MPI), and a run without it is one process and has no communicator.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace talus::core {

using Bytes = std::vector<std::byte>;

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;

  // Every rank sends out[r] to rank r (out has size() entries) and gets what each rank sent
  // it, by rank.
  virtual std::vector<Bytes> all_to_all(const std::vector<Bytes>& out) = 0;
  // Point to point with a few ranks whose sizes both sides know: send[k] to rank to[k], and
  // recv[k], sized already, filled from rank from[k]; all at once, so no order deadlocks.
  virtual void exchange(std::span<const int> to, const std::vector<Bytes>& send,
                        std::span<const int> from, std::vector<Bytes>& recv) = 0;
  // Element by element over the ranks, in place, the same on every rank.
  virtual void max(std::span<double> values) = 0;
  virtual void sum(std::span<double> values) = 0;
  // At `root`, every rank's bytes by rank; elsewhere nothing.
  virtual std::vector<Bytes> gather(const Bytes& mine, int root) = 0;
  // Every rank's bytes by rank, on every rank.
  virtual std::vector<Bytes> all_gather(const Bytes& mine) = 0;
  // Root's bytes on every rank.
  virtual void broadcast(Bytes& data, int root) = 0;
  // Ends every rank of the run: an error found on one rank, whose others would otherwise wait
  // at the next message for ever.
  [[noreturn]] virtual void abort(int code) = 0;
};

// Whether this build has MPI.
bool built_with_mpi();
// MPI's world communicator, MPI started (and ended when the communicator goes). Throws
// std::logic_error in a build without MPI.
std::unique_ptr<Comm> mpi_world();

// Plain values into bytes and back, for messages (trivially copyable types only).
template <class T>
void append_bytes(Bytes& out, const T* values, std::size_t count) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::size_t at = out.size();
  out.resize(at + count * sizeof(T));
  if (count > 0) std::memcpy(out.data() + at, values, count * sizeof(T));
}
template <class T>
void append_bytes(Bytes& out, const T& value) {
  append_bytes(out, &value, 1);
}

// A vector with its length in front, for ByteReader::append_to.
template <class T>
void append_vector(Bytes& out, const std::vector<T>& values) {
  append_bytes(out, static_cast<std::uint64_t>(values.size()));
  append_bytes(out, values.data(), values.size());
}

// Reads values off the front of a message.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    T value;
    get(&value, 1);
    return value;
  }
  template <class T>
  void get(T* values, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (count > 0) std::memcpy(values, bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
  }
  // A vector that append_vector wrote, appended to `into`.
  template <class T>
  void append_to(std::vector<T>& into) {
    const auto n = get<std::uint64_t>();
    const std::size_t at = into.size();
    into.resize(at + n);
    get(into.data() + at, n);
  }
  bool at_end() const { return at_ >= bytes_.size(); }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};

}  // namespace talus::core
