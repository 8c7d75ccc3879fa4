#include "talus/core/comm.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef TALUS_WITH_MPI
#include <mpi.h>

#include <cstdint>
#include <limits>
#endif

namespace talus::core {

#ifdef TALUS_WITH_MPI

namespace {

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("an MPI message over 2 GiB");
  return static_cast<int>(n);
}

class MpiComm final : public Comm {
 public:
  MpiComm() {
    int started = 0;
    MPI_Initialized(&started);
    if (!started) {
      // Open MPI's shared-memory transport copies a message of more than a few kB between
      // ranks of one machine through the kernel (CMA, a system call and page pinning each);
      // a rank's ghost update, tens to hundreds of kB every step, goes faster through its
      // copy-in, copy-out buffers (bench/README.md: the dense case's messages took half the
      // time). Unless the user chose otherwise.
      ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 0);
      // Threads share a rank's work, and only the thread that started MPI calls it.
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiComm() override {
    if (owns_) MPI_Finalize();
  }
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<Bytes> all_to_all(const std::vector<Bytes>& out) override {
    const auto n = static_cast<std::size_t>(size_);
    std::vector<int> send_count(n), recv_count(n), send_at(n), recv_at(n);
    for (std::size_t r = 0; r < n; ++r) send_count[r] = as_count(out[r].size());
    MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, MPI_COMM_WORLD);
    Bytes send, recv;
    std::size_t s = 0, q = 0;
    for (std::size_t r = 0; r < n; ++r) {
      send_at[r] = as_count(s);
      recv_at[r] = as_count(q);
      s += out[r].size();
      q += static_cast<std::size_t>(recv_count[r]);
    }
    send.reserve(s);
    for (const Bytes& b : out) send.insert(send.end(), b.begin(), b.end());
    recv.resize(q);
    MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), MPI_BYTE, recv.data(),
                  recv_count.data(), recv_at.data(), MPI_BYTE, MPI_COMM_WORLD);
    std::vector<Bytes> in(n);
    for (std::size_t r = 0; r < n; ++r) {
      const auto* from = recv.data() + recv_at[r];
      in[r].assign(from, from + recv_count[r]);
    }
    return in;
  }

  void exchange(std::span<const int> to, const std::vector<Bytes>& send, std::span<const int> from,
                std::vector<Bytes>& recv) override {
    requests_.resize(to.size() + from.size());
    std::size_t k = 0;
    for (std::size_t m = 0; m < from.size(); ++m)
      MPI_Irecv(recv[m].data(), as_count(recv[m].size()), MPI_BYTE, from[m], kTag, MPI_COMM_WORLD,
                &requests_[k++]);
    for (std::size_t m = 0; m < to.size(); ++m)
      MPI_Isend(send[m].data(), as_count(send[m].size()), MPI_BYTE, to[m], kTag, MPI_COMM_WORLD,
                &requests_[k++]);
    MPI_Waitall(as_count(k), requests_.data(), MPI_STATUSES_IGNORE);
  }

  void max(std::span<double> values) override {
    MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_DOUBLE, MPI_MAX,
                  MPI_COMM_WORLD);
  }
  void sum(std::span<double> values) override {
    MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_DOUBLE, MPI_SUM,
                  MPI_COMM_WORLD);
  }

  std::vector<Bytes> gather(const Bytes& mine, int root) override {
    const auto n = static_cast<std::size_t>(size_);
    int count = as_count(mine.size());
    std::vector<int> counts(n), at(n);
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, MPI_COMM_WORLD);
    Bytes all;
    if (rank_ == root) {
      std::size_t total = 0;
      for (std::size_t r = 0; r < n; ++r) {
        at[r] = as_count(total);
        total += static_cast<std::size_t>(counts[r]);
      }
      all.resize(total);
    }
    MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, root,
                MPI_COMM_WORLD);
    std::vector<Bytes> by_rank;
    if (rank_ != root) return by_rank;
    by_rank.resize(n);
    for (std::size_t r = 0; r < n; ++r)
      by_rank[r].assign(all.data() + at[r], all.data() + at[r] + counts[r]);
    return by_rank;
  }

  std::vector<Bytes> all_gather(const Bytes& mine) override {
    const auto n = static_cast<std::size_t>(size_);
    int count = as_count(mine.size());
    std::vector<int> counts(n), at(n);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::size_t total = 0;
    for (std::size_t r = 0; r < n; ++r) {
      at[r] = as_count(total);
      total += static_cast<std::size_t>(counts[r]);
    }
    Bytes all(total);
    MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE,
                   MPI_COMM_WORLD);
    std::vector<Bytes> by_rank(n);
    for (std::size_t r = 0; r < n; ++r)
      by_rank[r].assign(all.data() + at[r], all.data() + at[r] + counts[r]);
    return by_rank;
  }

  void broadcast(Bytes& data, int root) override {
    std::uint64_t n = data.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
    data.resize(n);
    MPI_Bcast(data.data(), as_count(data.size()), MPI_BYTE, root, MPI_COMM_WORLD);
  }

  [[noreturn]] void abort(int code) override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();  // MPI_Abort does not return; this tells the compiler so
  }

 private:
  static constexpr int kTag = 7;
  int rank_ = 0, size_ = 1;
  bool owns_ = false;
  std::vector<MPI_Request> requests_;
};

}  // namespace

bool built_with_mpi() { return true; }
std::unique_ptr<Comm> mpi_world() { return std::make_unique<MpiComm>(); }

#else

bool built_with_mpi() { return false; }
std::unique_ptr<Comm> mpi_world() {
  throw std::logic_error("Talus was built without MPI (install libopenmpi-dev and rebuild)");
}

#endif

}  // namespace talus::core
