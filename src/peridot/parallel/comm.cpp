#include "peridot/parallel/comm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "peridot/core/error.hpp"

#ifdef PERIDOT_HAVE_MPI
#include <mpi.h>
#endif

namespace peridot::par {

namespace {
__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;
#ifdef PERIDOT_HAVE_MPI
bool active() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}
template <class T>
MPI_Datatype type();
template <>
MPI_Datatype type<double>() {
  return MPI_DOUBLE;
}
template <>
MPI_Datatype type<std::uint8_t>() {
  return MPI_UINT8_T;
}
template <>
MPI_Datatype type<std::uint32_t>() {
  return MPI_UINT32_T;
}
template <>
MPI_Datatype type<std::int64_t>() {
  return MPI_INT64_T;
}

// The most values one MPI message of a gather carries: MPI's counts and displacements are int
// (set lower by detail::set_message_limit, for the tests of the path past it).
std::size_t message_limit = std::numeric_limits<int>::max();

template <class T>
std::vector<T> gather_any(const std::vector<T>& mine, bool all) {
  const int p = size();
  if (p == 1) return mine;
  const auto n = static_cast<std::uint64_t>(mine.size());
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(p));
  if (all)
    MPI_Allgather(&n, 1, MPI_UINT64_T, counts.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
  else
    MPI_Gather(&n, 1, MPI_UINT64_T, counts.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  // Every rank decides the path alike: rank 0's total, broadcast (the others' counts are not
  // known to them in a gather to rank 0).
  std::uint64_t total = 0;
  for (std::uint64_t c : counts) total += c;
  MPI_Bcast(&total, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  std::vector<T> out(all || rank() == 0 ? total : 0);
  if (total <= message_limit) {
    std::vector<int> c(static_cast<std::size_t>(p)), displs(static_cast<std::size_t>(p));
    int at = 0;
    for (std::size_t r = 0; r < c.size(); ++r) {
      c[r] = static_cast<int>(counts[r]);
      displs[r] = at;
      at += c[r];
    }
    if (all)
      MPI_Allgatherv(mine.data(), static_cast<int>(n), type<T>(), out.data(), c.data(),
                     displs.data(), type<T>(), MPI_COMM_WORLD);
    else
      MPI_Gatherv(mine.data(), static_cast<int>(n), type<T>(), out.data(), c.data(), displs.data(),
                  type<T>(), 0, MPI_COMM_WORLD);
    return out;
  }
  // Past it: each rank's block goes to rank 0 in messages of at most message_limit values and
  // 1 GiB (some MPI stacks count a message's bytes in an int), to 64-bit offsets, under a tag
  // of their own; an all-gather then broadcasts the whole in such pieces.
  constexpr int kTag = 0x6761;  // "ga"
  const std::uint64_t most =
      std::min<std::uint64_t>(message_limit, (std::uint64_t{1} << 30) / sizeof(T));
  auto piece = [most](std::uint64_t left) { return static_cast<int>(std::min(left, most)); };
  if (rank() == 0) {
    std::uint64_t at = 0;
    for (int r = 0; r < p; ++r) {
      const std::uint64_t c = counts[static_cast<std::size_t>(r)];
      if (r == 0) {
        std::copy(mine.begin(), mine.end(), out.begin());
      } else {
        for (std::uint64_t k = 0; k < c; k += static_cast<std::uint64_t>(piece(c - k)))
          MPI_Recv(out.data() + at + k, piece(c - k), type<T>(), r, kTag, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE);
      }
      at += c;
    }
  } else {
    for (std::uint64_t k = 0; k < n; k += static_cast<std::uint64_t>(piece(n - k)))
      MPI_Send(mine.data() + k, piece(n - k), type<T>(), 0, kTag, MPI_COMM_WORLD);
  }
  if (all)
    for (std::uint64_t k = 0; k < total; k += static_cast<std::uint64_t>(piece(total - k)))
      MPI_Bcast(out.data() + k, piece(total - k), type<T>(), 0, MPI_COMM_WORLD);
  return out;
}
#else
template <class T>
std::vector<T> gather_any(const std::vector<T>& mine, bool) {
  return mine;
}
#endif
}  // namespace

namespace detail {
void set_message_limit(std::size_t values) {
#ifdef PERIDOT_HAVE_MPI
  message_limit = values > 0 ? values : std::numeric_limits<int>::max();
#else
  (void)values;
#endif
}
}  // namespace detail

void init(int* argc, char*** argv) {
#ifdef PERIDOT_HAVE_MPI
  // Only under a launcher (mpirun, srun): a plain `peridot run` stays a process of its own and
  // does not pay MPI's start-up (nor keep its allocations to the end, which LeakSanitizer
  // would report).
  bool launched = false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE",
                        "MPI_LOCALNRANKS", "SLURM_PROCID"})
    launched |= std::getenv(v) != nullptr;
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
#else
  (void)argc;
  (void)argv;
#endif
}

namespace {
std::vector<void (*)()>& finalizers() {
  static std::vector<void (*)()> f;
  return f;
}
}  // namespace

void at_finalize(void (*fn)()) {
  finalizers().push_back(fn);
}

void finalize() {
  auto& f = finalizers();
  while (!f.empty()) {
    void (*fn)() = f.back();
    f.pop_back();
    fn();
  }
#ifdef PERIDOT_HAVE_MPI
  if (active()) MPI_Finalize();
#endif
}

int rank() {
#ifdef PERIDOT_HAVE_MPI
  if (!active()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
#else
  return 0;
#endif
}

int size() {
#ifdef PERIDOT_HAVE_MPI
  if (!active()) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
#else
  return 1;
#endif
}

bool distributed() {
  return size() > 1;
}

void barrier() {
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void abort(int code) {
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

double max(double v) {
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
#endif
  return v;
}

std::vector<double> max(std::vector<double> v) {
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1 && !v.empty())
    MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_MAX,
                  MPI_COMM_WORLD);
#endif
  return v;
}

double min(double v) {
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
#endif
  return v;
}

std::vector<std::uint64_t> sum(std::vector<std::uint64_t> v) {
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1 && !v.empty())
    MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_UINT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
#endif
  return v;
}

std::uint64_t sum(std::uint64_t v) {
  return sum(std::vector<std::uint64_t>{v})[0];
}

bool any(bool v) {
  return sum(std::uint64_t{v ? 1u : 0u}) > 0;
}

std::vector<double> reproducible_sums(const double* terms, std::size_t n, std::size_t k) {
  // Largest magnitude of each sum's terms, over every rank (exact), and whether all are finite.
  std::vector<double> big(2 * k, 0.0);  // [max |t|, 1 if some term is not finite]
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const double t = terms[i * k + j];
      if (!std::isfinite(t))
        big[k + j] = 1;
      else
        big[j] = std::max(big[j], std::abs(t));
    }
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1)
    MPI_Allreduce(MPI_IN_PLACE, big.data(), static_cast<int>(2 * k), MPI_DOUBLE, MPI_MAX,
                  MPI_COMM_WORLD);
#endif
  constexpr int kBits = 80;
  std::vector<int> scale(k, 0);
  for (std::size_t j = 0; j < k; ++j)
    scale[j] = big[j] > 0 ? kBits - std::ilogb(big[j]) - 1 : 0;  // |t| 2^scale < 2^kBits
  // 128-bit integer sums, as (low, high) words so that MPI can add them.
  std::vector<u128> acc(k, 0);
  std::vector<double> plain(k, 0.0);  // for sums with non-finite terms
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const double t = terms[i * k + j];
      if (big[k + j] != 0) {
        plain[j] += t;
        continue;
      }
      if (t == 0) continue;  // adds nothing (most terms of a contact force sum)
      const double scaled = std::ldexp(t, scale[j]);  // exact: a power of two
      const auto q = static_cast<i128>(scaled);       // truncated toward zero
      acc[j] += static_cast<u128>(q);                 // two's complement: wraps exactly
    }
#ifdef PERIDOT_HAVE_MPI
  if (size() > 1) {
    std::vector<std::uint64_t> words(2 * k);
    for (std::size_t j = 0; j < k; ++j) {
      words[2 * j] = static_cast<std::uint64_t>(acc[j]);
      words[2 * j + 1] = static_cast<std::uint64_t>(acc[j] >> 64);
    }
    const int p = size();
    std::vector<std::uint64_t> all(words.size() * static_cast<std::size_t>(p));
    MPI_Allgather(words.data(), static_cast<int>(words.size()), MPI_UINT64_T, all.data(),
                  static_cast<int>(words.size()), MPI_UINT64_T, MPI_COMM_WORLD);
    for (std::size_t j = 0; j < k; ++j) {
      u128 s = 0;
      for (int r = 0; r < p; ++r) {
        const std::size_t o = static_cast<std::size_t>(r) * words.size() + 2 * j;
        s += (static_cast<u128>(all[o + 1]) << 64) | all[o];
      }
      acc[j] = s;
    }
    // Non-finite sums: NaN or infinity whatever the order; add the ranks' plain sums.
    std::vector<double> gathered(plain.size() * static_cast<std::size_t>(p));
    MPI_Allgather(plain.data(), static_cast<int>(k), MPI_DOUBLE, gathered.data(),
                  static_cast<int>(k), MPI_DOUBLE, MPI_COMM_WORLD);
    for (std::size_t j = 0; j < k; ++j) {
      plain[j] = 0;
      for (int r = 0; r < p; ++r) plain[j] += gathered[static_cast<std::size_t>(r) * k + j];
    }
  }
#endif
  std::vector<double> out(k);
  for (std::size_t j = 0; j < k; ++j)
    out[j] = big[k + j] != 0
                 ? plain[j]
                 : std::ldexp(static_cast<double>(static_cast<i128>(acc[j])), -scale[j]);
  return out;
}

double reproducible_sum(const double* terms, std::size_t n) {
  return reproducible_sums(terms, n, 1)[0];
}

std::vector<double> allgatherv(const std::vector<double>& mine) {
  return gather_any(mine, true);
}
std::vector<std::uint32_t> allgatherv(const std::vector<std::uint32_t>& mine) {
  return gather_any(mine, true);
}
std::vector<std::int64_t> allgatherv(const std::vector<std::int64_t>& mine) {
  return gather_any(mine, true);
}
std::vector<double> gatherv(const std::vector<double>& mine) {
  return gather_any(mine, false);
}
std::vector<std::int64_t> gatherv(const std::vector<std::int64_t>& mine) {
  return gather_any(mine, false);
}
std::vector<std::uint8_t> gatherv(const std::vector<std::uint8_t>& mine) {
  return gather_any(mine, false);
}

std::vector<std::vector<double>> alltoallv(const std::vector<std::vector<double>>& to_rank) {
#ifdef PERIDOT_HAVE_MPI
  const int p = size();
  if (p > 1) {
    const auto up = static_cast<std::size_t>(p);
    std::vector<int> scount(up), rcount(up), sdispl(up, 0), rdispl(up, 0);
    for (std::size_t r = 0; r < up; ++r) scount[r] = static_cast<int>(to_rank[r].size());
    MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::vector<double> send;
    for (std::size_t r = 0; r < up; ++r) {
      sdispl[r] = static_cast<int>(send.size());
      send.insert(send.end(), to_rank[r].begin(), to_rank[r].end());
    }
    int total = 0;
    for (std::size_t r = 0; r < up; ++r) {
      rdispl[r] = total;
      total += rcount[r];
    }
    std::vector<double> recv(static_cast<std::size_t>(total));
    MPI_Alltoallv(send.data(), scount.data(), sdispl.data(), MPI_DOUBLE, recv.data(), rcount.data(),
                  rdispl.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    std::vector<std::vector<double>> out(up);
    for (std::size_t r = 0; r < up; ++r)
      out[r].assign(recv.begin() + rdispl[r], recv.begin() + rdispl[r] + rcount[r]);
    return out;
  }
#endif
  return to_rank;
}

std::vector<double> alltoallv(std::vector<double>&& send, const std::vector<std::size_t>& counts,
                              std::vector<std::size_t>& recv_counts) {
  const auto up = static_cast<std::size_t>(size());
  recv_counts.assign(up, 0);
#ifdef PERIDOT_HAVE_MPI
  if (up > 1) {
    constexpr std::size_t kMax = std::numeric_limits<int>::max();
    if (send.size() > kMax)
      throw std::length_error(
          fmt::format("an all-to-all of {} values: MPI's int counts and "
                      "displacements address at most 2^31 - 1",
                      send.size()));
    std::vector<int> scount(up), rcount(up), sdispl(up, 0), rdispl(up, 0);
    for (std::size_t r = 0; r < up; ++r) {
      scount[r] = static_cast<int>(counts[r]);
      if (r > 0) sdispl[r] = sdispl[r - 1] + scount[r - 1];
    }
    MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::size_t total = 0;
    for (std::size_t r = 0; r < up; ++r) {
      if (total + static_cast<std::size_t>(rcount[r]) > kMax)
        throw std::length_error("an all-to-all past 2^31 - 1 values received");
      rdispl[r] = static_cast<int>(total);
      total += static_cast<std::size_t>(rcount[r]);
      recv_counts[r] = static_cast<std::size_t>(rcount[r]);
    }
    std::vector<double> recv(total);
    MPI_Alltoallv(send.data(), scount.data(), sdispl.data(), MPI_DOUBLE, recv.data(), rcount.data(),
                  rdispl.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    send = {};
    return recv;
  }
#endif
  recv_counts[0] = counts[0];
  return std::move(send);
}

void broadcast(std::vector<double>& v) {
#ifdef PERIDOT_HAVE_MPI
  if (size() == 1) return;
  std::uint64_t n = v.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  v.resize(n);
  MPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
#else
  (void)v;
#endif
}

void broadcast(std::string& s, int root) {
#ifdef PERIDOT_HAVE_MPI
  if (size() == 1) return;
  std::uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  s.resize(n);
  MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
#else
  (void)s;
  (void)root;
#endif
}

void agree(const std::string& error) {
  if (!distributed()) {
    if (!error.empty()) throw RunFailure(error);
    return;
  }
  const double first = min(error.empty() ? static_cast<double>(size()) : rank());
  if (first >= size()) return;
  const int root = static_cast<int>(first);
  std::string message = error;
  broadcast(message, root);
  throw RunFailure(root == 0 ? message : fmt::format("rank {}: {}", root, message));
}

}  // namespace peridot::par
