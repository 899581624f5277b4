#include "peridot/parallel/decomposition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "peridot/parallel/comm.hpp"

#ifdef PERIDOT_HAVE_MPI
#include <mpi.h>
#endif

namespace peridot::par {

namespace {

void bisect(std::span<const double> x, std::span<const double> w, int dims,
            std::vector<std::uint32_t>& nodes, std::size_t begin, std::size_t end, int first,
            int parts, std::vector<int>& owner) {
  if (parts == 1 || end - begin == 0) {
    for (std::size_t k = begin; k < end; ++k) owner[nodes[k]] = first;
    return;
  }
  // The longest extent of the nodes' box.
  double lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = x[3 * nodes[begin] + d];
    hi[d] = lo[d];
  }
  for (std::size_t k = begin; k < end; ++k)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], x[3 * nodes[k] + d]);
      hi[d] = std::max(hi[d], x[3 * nodes[k] + d]);
    }
  int axis = 0;
  for (int d = 1; d < dims; ++d)
    if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
  const auto first_it = nodes.begin() + static_cast<std::ptrdiff_t>(begin);
  const auto end_it = nodes.begin() + static_cast<std::ptrdiff_t>(end);
  std::sort(first_it, end_it, [&](std::uint32_t a, std::uint32_t b) {
    const double xa = x[3 * a + axis], xb = x[3 * b + axis];
    return xa < xb || (xa == xb && a < b);
  });
  const int left = parts / 2;
  double total = 0;
  for (std::size_t k = begin; k < end; ++k) total += w[nodes[k]];
  const double target = total * left / parts;
  std::size_t cut = begin;
  double acc = 0;
  while (cut < end && acc + 0.5 * w[nodes[cut]] < target) acc += w[nodes[cut++]];
  bisect(x, w, dims, nodes, begin, cut, first, left, owner);
  bisect(x, w, dims, nodes, cut, end, first + left, parts - left, owner);
}

}  // namespace

std::vector<int> rcb_partition(std::span<const double> x, std::span<const double> weight, int parts,
                               int dims) {
  const std::size_t n = weight.size();
  if (x.size() != 3 * n) throw std::invalid_argument("rcb_partition: size mismatch");
  if (parts < 1) throw std::invalid_argument("rcb_partition: parts < 1");
  std::vector<int> owner(n, 0);
  std::vector<std::uint32_t> nodes(n);
  std::iota(nodes.begin(), nodes.end(), 0u);
  bisect(x, weight, dims, nodes, 0, n, 0, parts, owner);
  return owner;
}

std::size_t Halo::ghost_count() const {
  std::size_t c = 0;
  for (const auto& l : links) c += l.recv_end - l.recv_begin;
  return c;
}

std::size_t Halo::send_count() const {
  std::size_t c = 0;
  for (const auto& l : links) c += l.send.size();
  return c;
}

void Halo::exchange(double* field, int width) const {
  if (links.empty()) return;
  const auto w = static_cast<std::size_t>(width);
  // This rank's own nodes that it also holds as ghosts (a periodic cell's images): copied.
  const int me = rank();
  for (const auto& l : links) {
    if (l.rank != me) continue;
    for (std::size_t k = 0; k < l.send.size(); ++k)
      for (std::size_t c = 0; c < w; ++c)
        field[(l.recv_begin + k) * w + c] = field[l.send[k] * w + c];
  }
#ifdef PERIDOT_HAVE_MPI
  if (size() == 1) return;
  sendbuf_.resize(send_count() * w);
  std::vector<MPI_Request> req;
  req.reserve(2 * links.size());
  for (const auto& l : links) {
    const std::size_t count = (l.recv_end - l.recv_begin) * w;
    if (count == 0 || l.rank == me) continue;
    req.emplace_back();
    MPI_Irecv(field + l.recv_begin * w, static_cast<int>(count), MPI_DOUBLE, l.rank, 7,
              MPI_COMM_WORLD, &req.back());
  }
  std::size_t at = 0;
  for (const auto& l : links) {
    if (l.send.empty() || l.rank == me) continue;
    double* buf = sendbuf_.data() + at;
    for (std::size_t k = 0; k < l.send.size(); ++k)
      for (std::size_t c = 0; c < w; ++c) buf[k * w + c] = field[l.send[k] * w + c];
    req.emplace_back();
    MPI_Isend(buf, static_cast<int>(l.send.size() * w), MPI_DOUBLE, l.rank, 7, MPI_COMM_WORLD,
              &req.back());
    at += l.send.size() * w;
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
#endif
}

namespace {
// Local indices of the owned nodes named by their global indices (ascending owned_global).
std::vector<std::uint32_t> owned_locals(std::span<const std::uint32_t> owned_global,
                                        std::span<const std::uint32_t> wanted) {
  std::vector<std::uint32_t> out;
  out.reserve(wanted.size());
  for (std::uint32_t g : wanted) {
    const auto it = std::lower_bound(owned_global.begin(), owned_global.end(), g);
    if (it == owned_global.end() || *it != g)
      throw std::logic_error("build_halo: a rank asked for a node this rank does not own");
    out.push_back(static_cast<std::uint32_t>(it - owned_global.begin()));
  }
  return out;
}
}  // namespace

Halo build_halo(std::span<const std::uint32_t> owned_global,
                std::span<const std::uint32_t> ghost_global, std::span<const int> ghost_owner) {
  Halo h;
  const int p = size();
  const std::size_t owned = owned_global.size();
  if (p == 1) {
    // One process: every ghost is an image of an owned node.
    if (ghost_global.empty()) return h;
    for (int r : ghost_owner)
      if (r != 0) throw std::logic_error("build_halo: a ghost owned by a rank that does not exist");
    Halo::Link l;
    l.rank = 0;
    l.recv_begin = owned;
    l.recv_end = owned + ghost_global.size();
    l.send = owned_locals(owned_global, ghost_global);
    h.links.push_back(std::move(l));
    return h;
  }
#ifdef PERIDOT_HAVE_MPI
  // What this rank needs from each owner: its ghosts, grouped by owner (contiguous). A rank's
  // own entry (images of nodes it owns) goes through the same exchange of requests.
  std::vector<int> need(static_cast<std::size_t>(p), 0), give(static_cast<std::size_t>(p), 0);
  for (int r : ghost_owner) ++need[static_cast<std::size_t>(r)];
  MPI_Alltoall(need.data(), 1, MPI_INT, give.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<int> sdispl(static_cast<std::size_t>(p), 0), rdispl(static_cast<std::size_t>(p), 0);
  for (int r = 1; r < p; ++r) {
    sdispl[static_cast<std::size_t>(r)] =
        sdispl[static_cast<std::size_t>(r - 1)] + need[static_cast<std::size_t>(r - 1)];
    rdispl[static_cast<std::size_t>(r)] =
        rdispl[static_cast<std::size_t>(r - 1)] + give[static_cast<std::size_t>(r - 1)];
  }
  const std::size_t total_give = static_cast<std::size_t>(rdispl.back() + give.back());
  std::vector<std::uint32_t> asked(total_give);
  MPI_Alltoallv(ghost_global.data(), need.data(), sdispl.data(), MPI_UINT32_T, asked.data(),
                give.data(), rdispl.data(), MPI_UINT32_T, MPI_COMM_WORLD);
  for (int r = 0; r < p; ++r) {
    const auto ur = static_cast<std::size_t>(r);
    if (need[ur] == 0 && give[ur] == 0) continue;
    Halo::Link l;
    l.rank = r;
    l.recv_begin = owned + static_cast<std::size_t>(sdispl[ur]);
    l.recv_end = l.recv_begin + static_cast<std::size_t>(need[ur]);
    l.send = owned_locals(owned_global, std::span<const std::uint32_t>(asked).subspan(
                                            static_cast<std::size_t>(rdispl[ur]),
                                            static_cast<std::size_t>(give[ur])));
    h.links.push_back(std::move(l));
  }
#else
  (void)ghost_owner;
#endif
  return h;
}

}  // namespace peridot::par
