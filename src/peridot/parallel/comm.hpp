#pragma once
// The process group of a run: MPI_COMM_WORLD in a build with MPI (PERIDOT_HAVE_MPI), a group of
// one otherwise. Every function is safe to call in a serial run and in a test binary that never
// initialised MPI (they then act on a group of one).
//
// Collectives (everything but rank/size/is_root) must be called by every rank in the same order.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace peridot::par {

// Initialises MPI when the build has it and a launcher (mpirun, srun) started the process
// (main calls this first); finalize at exit.
void init(int* argc, char*** argv);
void finalize();
// A library on MPI (PETSc) that must be finalised before MPI: finalize runs fn first (the last
// registered first).
void at_finalize(void (*fn)());

int rank();
int size();
inline bool is_root() {
  return rank() == 0;
}
bool distributed();  // size() > 1

void barrier();
// Aborts every rank (an error on one rank that the others cannot see).
[[noreturn]] void abort(int code);

// Exact collectives on plain values.
double max(double v);
std::vector<double> max(std::vector<double> v);  // element-wise
double min(double v);
std::uint64_t sum(std::uint64_t v);
std::vector<std::uint64_t> sum(std::vector<std::uint64_t> v);
bool any(bool v);

// Reproducible sums of per-node terms: the result does not depend on how the terms are split
// among ranks and threads, or on their order. Each term is rounded to a multiple of
// 2^(e - 80), e the exponent of the largest |term| over all ranks, and the multiples are added
// as 128-bit integers (exact), then converted to double once. The error is at most
// n 2^(e - 81): far below a double's rounding of the largest term. Non-finite terms give the
// plain sum's NaN or infinity.
//
// terms: k sums at once, term j of node i at terms[i * k + j].
std::vector<double> reproducible_sums(const double* terms, std::size_t n, std::size_t k);
double reproducible_sum(const double* terms, std::size_t n);

// Gathers variable-length blocks to every rank, in rank order. Any total that fits in memory:
// past 2^31 - 1 values (MPI's int counts) the blocks go in messages of at most that many.
std::vector<double> allgatherv(const std::vector<double>& mine);
std::vector<std::uint32_t> allgatherv(const std::vector<std::uint32_t>& mine);
std::vector<std::int64_t> allgatherv(const std::vector<std::int64_t>& mine);
// To rank 0 only (others get an empty vector).
std::vector<double> gatherv(const std::vector<double>& mine);
std::vector<std::int64_t> gatherv(const std::vector<std::int64_t>& mine);
std::vector<std::uint8_t> gatherv(const std::vector<std::uint8_t>& mine);
// Personalised exchange: to_rank[r] goes to rank r (to_rank has size() entries); returns, in
// rank order, what each rank sent to this one.
std::vector<std::vector<double>> alltoallv(const std::vector<std::vector<double>>& to_rank);
// The same from one buffer, without a copy of it: send holds counts[0] values for rank 0, then
// counts[1] for rank 1, ...; it is released once sent. Returns what came, in rank order,
// recv_counts[r] values from rank r. Past 2^31 - 1 values a side: std::length_error.
std::vector<double> alltoallv(std::vector<double>&& send, const std::vector<std::size_t>& counts,
                              std::vector<std::size_t>& recv_counts);
namespace detail {
// The most values one message of allgatherv/gatherv carries (0: MPI's int limit, 2^31 - 1); a
// lower limit exercises the path past it in tests.
void set_message_limit(std::size_t values);
}  // namespace detail

// Broadcast from rank 0 (or root).
void broadcast(std::vector<double>& v);
void broadcast(std::string& s, int root = 0);

// An error that one or more ranks met where every rank takes part (an output written at a
// step every rank knows): error is this rank's message, empty when it met none. When any rank
// met one, throws RunFailure on every rank with the message of the lowest such rank, so that
// every rank ends with the same message and exit status, and none waits for another.
void agree(const std::string& error);

}  // namespace peridot::par
