#pragma once
// The region setup's nodes on the wire (problem/region.cpp): a node's record while setup moves
// it between ranks, the all-to-all that moves them, the boxes that decide which ranks need
// which nodes, and the exclusive scan over the ranks. Internal to the region setup.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "peridot/parallel/comm.hpp"

namespace peridot::region_wire {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A node while setup moves it between ranks: its block, its index in its block's lattice or
// node file (generation order), its Morton key, once known its serial index, its position,
// (node files) its volume and (pressures) its lattice point before jitter.
struct Node {
  std::uint16_t block = 0;
  std::uint32_t gen = 0;
  std::uint64_t key = 0;
  std::uint32_t serial = 0;
  std::uint32_t bonds = 0;  // its bond count, once known
  double x[3] = {0, 0, 0};
  double volume = 0;        // node files' nodes; a lattice block's nodes have their block's
  double p[3] = {0, 0, 0};  // pressures: x before jitter (the exposed facets' points)
};
inline constexpr double kTwo32 = 4294967296.0;

// Doubles per node on the wire, every field exact: x, y, z, block 2^32 + gen, bonds 2^32 + serial
// (bonds < 2^21), where a block is a node file's the volume, and where the deck has a pressure
// the point before jitter. The key is not sent: the receiver computes it again from x.
struct Wire {
  bool volumes = false;  // a block is a node file's (or a mesh's)
  bool points = false;   // a pressure load
  std::size_t width = 5;

  void set(bool with_volumes, bool with_points) {
    volumes = with_volumes;
    points = with_points;
    width = 5 + (volumes ? 1 : 0) + (points ? 3 : 0);
  }
  void pack(const Node& n, std::vector<double>& out) const {
    out.insert(out.end(),
               {n.x[0], n.x[1], n.x[2], n.block * kTwo32 + n.gen, n.bonds * kTwo32 + n.serial});
    if (volumes) out.push_back(n.volume);
    if (points) out.insert(out.end(), {n.p[0], n.p[1], n.p[2]});
  }
  Node unpack(const double* v) const {
    Node n;
    for (int d = 0; d < 3; ++d) n.x[d] = v[d];
    const auto a = static_cast<std::uint64_t>(v[3]), b = static_cast<std::uint64_t>(v[4]);
    n.block = static_cast<std::uint16_t>(a >> 32);
    n.gen = static_cast<std::uint32_t>(a & 0xffffffffu);
    n.bonds = static_cast<std::uint32_t>(b >> 32);
    n.serial = static_cast<std::uint32_t>(b & 0xffffffffu);
    std::size_t at = 5;
    if (volumes) n.volume = v[at++];
    if (points)
      for (int d = 0; d < 3; ++d) n.p[d] = v[at + d];
    return n;
  }
};

// Sends to[r] to rank r (each released once copied into the one send buffer) and returns what
// came, in rank order; source (when given): the rank each came from.
inline std::vector<Node> send_nodes(const Wire& wire, std::vector<std::vector<double>>& to,
                                    std::vector<int>* source = nullptr) {
  std::vector<std::size_t> counts(to.size()), recv_counts;
  std::size_t total = 0;
  for (std::size_t r = 0; r < to.size(); ++r) total += counts[r] = to[r].size();
  std::vector<double> send;
  send.reserve(total);
  for (auto& t : to) {
    send.insert(send.end(), t.begin(), t.end());
    t = {};
  }
  const std::vector<double> recv = par::alltoallv(std::move(send), counts, recv_counts);
  std::vector<Node> out;
  out.reserve(recv.size() / wire.width);
  std::size_t k = 0;
  for (std::size_t r = 0; r < recv_counts.size(); ++r)
    for (std::size_t end = k + recv_counts[r]; k + wire.width <= end; k += wire.width) {
      out.push_back(wire.unpack(&recv[k]));
      if (source) source->push_back(static_cast<int>(r));
    }
  return out;
}

// The serial order: blocks in deck order, each by Morton key, ties in generation order (the
// stable sort of neighbor::morton_order over the block in generation order).
inline bool before(const Node& a, const Node& b) {
  return std::tie(a.block, a.key, a.gen) < std::tie(b.block, b.key, b.gen);
}

struct Box {
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  bool empty() const { return !(lo[0] <= hi[0]); }
};

// The boxes of groups of nodes (group(n) < groups): a block's share, or every node.
template <class Group>
std::vector<Box> boxes_of(const std::vector<Node>& nodes, std::size_t groups, Group&& group) {
  std::vector<Box> out(groups);
  for (const Node& n : nodes) {
    Box& b = out[group(n)];
    for (int d = 0; d < 3; ++d) {
      b.lo[d] = std::min(b.lo[d], n.x[d]);
      b.hi[d] = std::max(b.hi[d], n.x[d]);
    }
  }
  return out;
}

// The box grown as distribute()'s near_points grows it: past the reach by a margin for the
// rounding of the distance test and of the bounds.
inline Box grown(Box b, double reach) {
  if (b.empty()) return b;
  double scale = 0;
  for (int d = 0; d < 3; ++d) scale = std::max({scale, std::abs(b.lo[d]), std::abs(b.hi[d])});
  const double margin = 1.001 * reach + 1e-12 * scale;
  for (int d = 0; d < 3; ++d) {
    b.lo[d] -= margin;
    b.hi[d] += margin;
  }
  return b;
}

inline bool inside(const double* p, const Box& b) {
  return p[0] >= b.lo[0] && p[0] <= b.hi[0] && p[1] >= b.lo[1] && p[1] <= b.hi[1] &&
         p[2] >= b.lo[2] && p[2] <= b.hi[2];
}

// Every rank's nodes within reach of this rank's nodes: each rank sends the others those of its
// nodes inside their grown boxes, one box per group of nodes (group(n) < groups: a block's
// share, the blocks' shares lying far apart, or every node). source: the rank each came from.
template <class Group>
std::vector<Node> near_from_others(const Wire& wire, const std::vector<Node>& mine, double reach,
                                   std::size_t groups, Group&& group, std::vector<int>* source) {
  const int parts = par::size(), me = par::rank();
  const std::vector<Box> own = boxes_of(mine, groups, group);
  std::vector<double> flat(6 * groups);
  for (std::size_t g = 0; g < groups; ++g)
    for (int d = 0; d < 3; ++d) {
      flat[6 * g + d] = own[g].lo[d];
      flat[6 * g + 3 + d] = own[g].hi[d];
    }
  const std::vector<double> all = par::allgatherv(flat);
  // The box of all this rank's nodes: another rank's grown box that misses it holds none of
  // them, so each node is tested against the few ranks near this one only, not every rank.
  Box mine_box;
  for (const Box& b : own)
    for (int d = 0; d < 3; ++d) {
      mine_box.lo[d] = std::min(mine_box.lo[d], b.lo[d]);
      mine_box.hi[d] = std::max(mine_box.hi[d], b.hi[d]);
    }
  auto meets_mine = [&](const Box& b) {
    for (int d = 0; d < 3; ++d)
      if (b.hi[d] < mine_box.lo[d] || b.lo[d] > mine_box.hi[d]) return false;
    return true;
  };
  std::vector<std::vector<double>> to(static_cast<std::size_t>(parts));
  for (int q = 0; q < parts; ++q) {
    if (q == me || mine_box.empty()) continue;
    std::vector<Box> theirs;
    for (std::size_t g = 0; g < groups; ++g) {
      Box b;
      for (int d = 0; d < 3; ++d) {
        b.lo[d] = all[6 * (groups * static_cast<std::size_t>(q) + g) + d];
        b.hi[d] = all[6 * (groups * static_cast<std::size_t>(q) + g) + 3 + d];
      }
      b = grown(b, reach);
      if (!b.empty() && meets_mine(b)) theirs.push_back(b);
    }
    if (theirs.empty()) continue;
    for (const Node& n : mine)
      for (const Box& b : theirs)
        if (inside(n.x, b)) {
          wire.pack(n, to[static_cast<std::size_t>(q)]);
          break;
        }
  }
  return send_nodes(wire, to, source);
}

// The exclusive sum over the ranks before this one of each rank's value, and the total.
inline std::uint64_t before_me(std::uint64_t mine, std::uint64_t& total) {
  std::vector<std::uint64_t> all(static_cast<std::size_t>(par::size()), 0);
  all[static_cast<std::size_t>(par::rank())] = mine;
  all = par::sum(std::move(all));
  std::uint64_t at = 0;
  total = 0;
  for (std::size_t r = 0; r < all.size(); ++r) {
    if (static_cast<int>(r) == par::rank()) at = total;
    total += all[r];
  }
  return at;
}

}  // namespace peridot::region_wire
