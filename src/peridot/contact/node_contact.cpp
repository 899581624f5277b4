// Node-node contact (contact.hpp): the candidate pairs by a cell-list search over current
// positions, the view of other ranks' contact nodes in a distributed run, and the pair forces
// with their friction.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "peridot/contact/contact.hpp"
#include "peridot/core/simd.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/parallel/reduce.hpp"

namespace peridot::contact {

namespace {

// A cell grid over the current positions of one block's nodes.
struct BlockGrid {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double inv_cell = 1;
  long n[3] = {1, 1, 1};
  double cell = 1;
  std::vector<std::uint32_t> start;  // ncells + 1
  std::vector<std::uint32_t> nodes;  // node indices by cell
  std::vector<double> px, py, pz;    // their positions, one per entry of nodes (contiguous)
  long cell_of(double x, int d) const {
    const long c = static_cast<long>(std::floor((x - lo[d]) * inv_cell));
    return std::clamp(c, 0L, n[d] - 1);
  }
  std::size_t index(long i, long j, long k) const {
    return static_cast<std::size_t>((k * n[1] + j) * n[0] + i);
  }
};

// A grid over the current positions y (3 per node) of the given nodes.
BlockGrid build_grid(const std::vector<double>& y, const std::vector<std::uint32_t>& list,
                     double cell) {
  BlockGrid g;
  const std::size_t nn = list.size();
  if (nn == 0) return g;
  for (int d = 0; d < 3; ++d) g.lo[d] = g.hi[d] = y[3 * list[0] + d];
  for (std::uint32_t i : list)
    for (int d = 0; d < 3; ++d) {
      g.lo[d] = std::min(g.lo[d], y[3 * i + d]);
      g.hi[d] = std::max(g.hi[d], y[3 * i + d]);
    }
  // A block spread far (fragments) would need many empty cells: cells grow until their count
  // is at most a few per node.
  for (;;) {
    g.cell = cell;
    g.inv_cell = 1.0 / cell;
    double count = 1;
    for (int d = 0; d < 3; ++d) {
      g.n[d] = std::max(1L, static_cast<long>(std::floor((g.hi[d] - g.lo[d]) * g.inv_cell)) + 1);
      count *= static_cast<double>(g.n[d]);
    }
    if (count <= 8.0 * static_cast<double>(nn) + 64) break;
    cell *= 1.5;
  }
  const std::size_t ncells = static_cast<std::size_t>(g.n[0] * g.n[1] * g.n[2]);
  g.start.assign(ncells + 1, 0);
  std::vector<std::uint32_t> cell_of(nn);
  for (std::size_t k = 0; k < nn; ++k) {
    const std::uint32_t i = list[k];
    const std::size_t c =
        g.index(g.cell_of(y[3 * i], 0), g.cell_of(y[3 * i + 1], 1), g.cell_of(y[3 * i + 2], 2));
    cell_of[k] = static_cast<std::uint32_t>(c);
    ++g.start[c + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) g.start[c + 1] += g.start[c];
  g.nodes.resize(nn);
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t k = 0; k < nn; ++k) g.nodes[fill[cell_of[k]]++] = list[k];
  g.px.resize(nn);
  g.py.resize(nn);
  g.pz.resize(nn);
  for (std::size_t q = 0; q < nn; ++q) {
    g.px[q] = y[3 * g.nodes[q]];
    g.py[q] = y[3 * g.nodes[q] + 1];
    g.pz[q] = y[3 * g.nodes[q] + 2];
  }
  return g;
}

// Serial index of a local node (families are listed in ascending serial index).
inline std::uint32_t serial_index(const Model& m, std::size_t i) {
  return m.global_index.empty() ? static_cast<std::uint32_t>(i) : m.global_index[i];
}

}  // namespace

bool Contact::must_search(const Model& m) const {
  const Settings& s = *settings_;
  if (last_search_ < 0 || evaluations_ - last_search_ >= s.search_every) return true;
  // Largest displacement per block since the search.
  std::vector<double> moved(nb_, 0.0);
  for (std::size_t b = 0; b < nb_; ++b) {
    if (!in_contact_[b]) continue;
    const BlockInfo& blk = m.blocks[b];
    double mx = 0;
#pragma omp parallel for reduction(max : mx) schedule(static) if (blk.size() > kSerialBelow)
    for (std::size_t i = blk.begin; i < blk.end; ++i) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = m.x[3 * i + c] + m.u[3 * i + c] - y_search_[3 * i + c];
        d2 += d * d;
      }
      mx = std::max(mx, d2);
    }
    moved[b] = std::sqrt(mx);
  }
  moved = par::max(std::move(moved));  // every rank decides alike
  const double skin = s.search_radius - s.radius;
  for (std::size_t a = 0; a < nb_; ++a)
    for (std::size_t b = a; b < nb_; ++b)
      if (active_[a * nb_ + b] && moved[a] + moved[b] >= skin) return true;
  return false;
}

void Contact::refresh_view(const Model& m) {
  const std::size_t n = m.num_nodes;
  double* y = view_y_.data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
  for (std::size_t k = 0; k < 3 * n; ++k) y[k] = m.x[k] + m.u[k];
  remote_.exchange(view_y_, 3);
  if (node_friction_) {
    std::copy(m.v.begin(), m.v.begin() + static_cast<std::ptrdiff_t>(3 * n), view_v_.begin());
    remote_.exchange(view_v_, 3);
  }
}

void Contact::build_view(const Model& m) {
  const Settings& s = *settings_;
  const std::size_t n = m.num_nodes;
  // Owned nodes first.
  view_y_.resize(3 * n);
  view_x_.assign(m.x.begin(), m.x.begin() + static_cast<std::ptrdiff_t>(3 * n));
  view_vol_.assign(m.volume.begin(), m.volume.begin() + static_cast<std::ptrdiff_t>(n));
  view_block_.assign(m.block.begin(), m.block.begin() + static_cast<std::ptrdiff_t>(n));
  view_serial_.resize(n);
  for (std::size_t i = 0; i < n; ++i) view_serial_[i] = serial_index(m, i);
  for (std::size_t k = 0; k < 3 * n; ++k) view_y_[k] = m.x[k] + m.u[k];
  if (node_friction_) {
    view_v_.assign(m.v.begin(), m.v.begin() + static_cast<std::ptrdiff_t>(3 * n));
    view_rho_.assign(m.density.begin(), m.density.begin() + static_cast<std::ptrdiff_t>(n));
  }
  remote_.links.clear();
  if (!par::distributed()) return;
  // Remote nodes: every other rank's contact nodes within the search radius of the box of this
  // rank's (current positions). Each rank sends what falls in the others' boxes.
  const double sr = s.search_radius;
  std::vector<double> box = {
      std::numeric_limits<double>::infinity(),  std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(),  -std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < n; ++i)
    if (in_contact_[m.block[i]])
      for (int d = 0; d < 3; ++d) {
        box[static_cast<std::size_t>(d)] =
            std::min(box[static_cast<std::size_t>(d)], view_y_[3 * i + d]);
        box[static_cast<std::size_t>(3 + d)] =
            std::max(box[static_cast<std::size_t>(3 + d)], view_y_[3 * i + d]);
      }
  const std::vector<double> boxes = par::allgatherv(box);
  const auto p = static_cast<std::size_t>(par::size()), me = static_cast<std::size_t>(par::rank());
  std::vector<std::vector<double>> out(p);
  std::vector<std::vector<std::uint32_t>> send(p);
  // serial index, block, volume, x (3), y (3), and with friction density, v (3)
  const std::size_t kPack = node_friction_ ? 13 : 9;
  for (std::size_t r = 0; r < p; ++r) {
    if (r == me) continue;
    const double* b = &boxes[6 * r];
    for (std::size_t i = 0; i < n; ++i) {
      if (!in_contact_[m.block[i]]) continue;
      bool inside = true;
      for (int d = 0; d < 3; ++d)
        inside &= view_y_[3 * i + d] >= b[d] - sr && view_y_[3 * i + d] <= b[3 + d] + sr;
      if (!inside) continue;
      send[r].push_back(static_cast<std::uint32_t>(i));
      out[r].insert(out[r].end(),
                    {static_cast<double>(view_serial_[i]), static_cast<double>(m.block[i]),
                     m.volume[i], m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], view_y_[3 * i],
                     view_y_[3 * i + 1], view_y_[3 * i + 2]});
      if (node_friction_)
        out[r].insert(out[r].end(), {m.density[i], m.v[3 * i], m.v[3 * i + 1], m.v[3 * i + 2]});
    }
  }
  const auto in = par::alltoallv(out);
  for (std::size_t r = 0; r < p; ++r) {
    const std::size_t count = in[r].size() / kPack;
    if (count == 0 && send[r].empty()) continue;
    par::Halo::Link link;
    link.rank = static_cast<int>(r);
    link.send = std::move(send[r]);
    link.recv_begin = view_serial_.size();
    for (std::size_t k = 0; k < count; ++k) {
      const double* q = &in[r][kPack * k];
      view_serial_.push_back(static_cast<std::uint32_t>(q[0]));
      view_block_.push_back(static_cast<std::uint16_t>(q[1]));
      view_vol_.push_back(q[2]);
      view_x_.insert(view_x_.end(), {q[3], q[4], q[5]});
      view_y_.insert(view_y_.end(), {q[6], q[7], q[8]});
      if (node_friction_) {
        view_rho_.push_back(q[9]);
        view_v_.insert(view_v_.end(), {q[10], q[11], q[12]});
      }
    }
    link.recv_end = view_serial_.size();
    remote_.links.push_back(std::move(link));
  }
}

void Contact::search(const Model& m) {
  const Settings& s = *settings_;
  const double sr = s.search_radius, sr2 = sr * sr;
  build_view(m);
  const std::size_t nv = view_serial_.size();
  std::vector<BlockGrid> grids(nb_);
  {
    std::vector<std::vector<std::uint32_t>> members(nb_);
    for (std::size_t v = 0; v < nv; ++v)
      if (in_contact_[view_block_[v]])
        members[view_block_[v]].push_back(static_cast<std::uint32_t>(v));
    for (std::size_t b = 0; b < nb_; ++b)
      if (in_contact_[b]) grids[b] = build_grid(view_y_, members[b], sr);
  }
  const bool pmb = s.form == Settings::Form::Pmb;
  const double far2 = (s.radius / 0.9) * (s.radius / 0.9) * (1 + 1e-9);
  const double* y = view_y_.data();
  const double* x0 = view_x_.data();

  struct Candidate {
    std::uint32_t serial, j;
    std::uint64_t bond;
    double reach;
  };
  // Node i's candidates, in ascending serial index (so that its sum has one order on any
  // number of ranks).
  auto collect = [&](std::size_t i, std::vector<Candidate>& list, std::vector<std::uint64_t>& keys,
                     std::vector<std::uint64_t>& mark) {
    list.clear();
    keys.clear();
    const std::size_t a = view_block_[i];
    if (!in_contact_[a]) return;
    const double* yi = y + 3 * i;
    for (std::size_t b = 0; b < nb_; ++b) {
      if (!active_[a * nb_ + b]) continue;
      const BlockGrid& g = grids[b];
      if (g.nodes.empty()) continue;
      bool outside = false;
      for (int d = 0; d < 3; ++d) outside |= yi[d] < g.lo[d] - sr || yi[d] > g.hi[d] + sr;
      if (outside) continue;
      // The cells within sr of yi: w cells either side (w = 1 for cells of sr), less those whose
      // nearest point is farther than sr (with a margin for the cells' rounding; the distance
      // test below is exact). In each row (j, k) the cells kept are consecutive, so their nodes
      // are one run of g.nodes, scanned 8 at a time where AVX-512 is built. Cells of sr/2 were
      // faster on the LAMMPS indenter problem and slower on the ceramic tile.
      const long ci = g.cell_of(yi[0], 0), cj = g.cell_of(yi[1], 1), ck = g.cell_of(yi[2], 2);
      const long w = static_cast<long>(std::ceil(sr * g.inv_cell));
      auto gap = [&](long c, int d) {
        const double a = g.lo[d] + static_cast<double>(c) * g.cell, b = a + g.cell;
        const double e = yi[d] < a ? a - yi[d] : (yi[d] > b ? yi[d] - b : 0.0);
        return e * e;
      };
      // A node within sr: its candidate entry.
      auto take = [&](std::uint32_t q) {
        const std::uint32_t jn = g.nodes[q];
        if (jn == i) return;
        // Bonds within a block: only broken ones let contact act (checked per step).
        double reach = s.radius;
        if (pmb || a == b) {
          double x2 = 0;
          for (int d = 0; d < 3; ++d) {
            const double e = x0[3 * jn + d] - x0[3 * i + d];
            x2 += e * e;
          }
          // Pairs surely beyond R_c / 0.9 apart keep R_c (no square root needed).
          if (x2 <= far2) reach = std::min(reach, 0.9 * std::sqrt(x2));
        }
        list.push_back({view_serial_[jn], jn, kNoBond, reach});
      };
      const double prune = sr2 * (1 + 1e-9);
      for (long k = std::max(0L, ck - w); k <= std::min(g.n[2] - 1, ck + w); ++k) {
        const double gk = gap(k, 2);
        if (gk > prune) continue;
        for (long j = std::max(0L, cj - w); j <= std::min(g.n[1] - 1, cj + w); ++j) {
          const double gjk = gk + gap(j, 1);
          if (gjk > prune) continue;
          long c0 = std::max(0L, ci - w), c1 = std::min(g.n[0] - 1, ci + w);
          while (c0 <= c1 && gjk + gap(c0, 0) > prune) ++c0;
          while (c1 >= c0 && gjk + gap(c1, 0) > prune) --c1;
          if (c0 > c1) continue;
          const std::uint32_t q0 = g.start[g.index(c0, j, k)], q1 = g.start[g.index(c1, j, k) + 1];
#ifdef PERIDOT_SIMD_AVX512
          const __m512d yx = _mm512_set1_pd(yi[0]), yy = _mm512_set1_pd(yi[1]),
                        yz = _mm512_set1_pd(yi[2]), r2max = _mm512_set1_pd(sr2);
          for (std::uint32_t q = q0; q < q1; q += 8) {
            const unsigned n = std::min(8u, q1 - q);
            const __mmask8 lanes = static_cast<__mmask8>((1u << n) - 1);
            const __m512d ex = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, g.px.data() + q), yx);
            const __m512d ey = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, g.py.data() + q), yy);
            const __m512d ez = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, g.pz.data() + q), yz);
            const __m512d r2 =
                _mm512_fmadd_pd(ez, ez, _mm512_fmadd_pd(ey, ey, _mm512_mul_pd(ex, ex)));
            unsigned hit = _mm512_mask_cmp_pd_mask(lanes, r2, r2max, _CMP_LT_OQ);
            for (; hit != 0; hit &= hit - 1)
              take(q + static_cast<std::uint32_t>(std::countr_zero(hit)));
          }
#else
          for (std::uint32_t q = q0; q < q1; ++q) {
            const double ex = g.px[q] - yi[0], ey = g.py[q] - yi[1], ez = g.pz[q] - yi[2];
            if (ex * ex + ey * ey + ez * ez < sr2) take(q);
          }
#endif
        }
      }
    }
    if (list.empty()) return;
    // Ascending serial index, as 8-byte keys (serial, place in list): insertion sort for the
    // usual few dozen (the runs come out nearly in order), std::sort for crowded nodes.
    for (std::size_t q = 0; q < list.size(); ++q)
      keys.push_back(std::uint64_t{list[q].serial} << 32 | q);
    if (keys.size() > 64) {
      std::sort(keys.begin(), keys.end());
    } else {
      for (std::size_t q = 1; q < keys.size(); ++q) {
        const std::uint64_t key = keys[q];
        std::size_t p = q;
        for (; p > 0 && keys[p - 1] > key; --p) keys[p] = keys[p - 1];
        keys[p] = key;
      }
    }
    // Bonded candidates.
    const std::uint64_t k0 = m.families.offset[i], k1 = m.families.offset[i + 1];
    const std::uint32_t* nbr = m.families.neighbor.data();
    if (8 * list.size() <= k1 - k0) {
      // Few candidates against a large family: a binary search for each (the family is in
      // ascending serial index).
      for (Candidate& c : list) {
        const std::uint32_t* at = std::lower_bound(
            nbr + k0, nbr + k1, c.serial,
            [&](std::uint32_t j, std::uint32_t v) { return serial_index(m, j) < v; });
        if (at != nbr + k1 && serial_index(m, *at) == c.serial)
          c.bond = static_cast<std::uint64_t>(at - nbr);
      }
    } else if (m.num_ghosts == 0) {
      // Families reach owned nodes only, whose view index is their own: mark each family member
      // with its bond (a mark is valid if it points into i's family at that member, so marks left
      // by other nodes need no clearing).
      for (std::uint64_t k = k0; k < k1; ++k) mark[nbr[k]] = k;
      for (Candidate& c : list) {
        const std::uint64_t k = mark[c.j];
        if (k >= k0 && k < k1 && nbr[k] == c.j) c.bond = k;
      }
    } else {
      // One merge of the two lists, both ascending in serial index.
      std::uint64_t k = k0;
      for (const std::uint64_t key : keys) {
        Candidate& c = list[key & 0xffffffffu];
        while (k < k1 && serial_index(m, nbr[k]) < c.serial) ++k;
        if (k < k1 && serial_index(m, nbr[k]) == c.serial) c.bond = k;
      }
    }
  };

  // One visit per node: each thread keeps its (contiguous, static) range's candidates, which
  // are then laid out in node order.
  const std::size_t n = m.num_nodes;
  std::vector<std::uint64_t> count(n, 0);
  // The per-thread lists keep their capacity from one search to the next.
  std::vector<std::vector<FoundPair>>& found = found_;
#pragma omp parallel if (n > kSerialBelow)
  {
#pragma omp single
    if (found.size() < static_cast<std::size_t>(omp_get_num_threads())) {
      found.resize(static_cast<std::size_t>(omp_get_num_threads()));
      marks_.resize(found.size());
    }
    std::vector<FoundPair>& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
    mine.clear();
    std::vector<Candidate> list;
    std::vector<std::uint64_t> keys;
    // Marks (see collect) stay valid from one search to the next: only their size may change.
    std::vector<std::uint64_t>& mark = marks_[static_cast<std::size_t>(omp_get_thread_num())];
    if (m.num_ghosts == 0) mark.resize(nv, kNoBond);
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      collect(i, list, keys, mark);
      count[i] = list.size();
      for (const std::uint64_t key : keys) {
        const Candidate& c = list[key & 0xffffffffu];
        mine.push_back({c.j, c.bond, c.reach});
      }
    }
  }
  off_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) off_[i + 1] = off_[i] + count[i];
  partner_.resize(off_[n]);
  bond_.resize(off_[n]);
  reach_.resize(off_[n]);
  {
    std::uint64_t at = 0;
    for (const auto& part : found)
      for (const FoundPair& c : part) {
        partner_[at] = c.j;
        bond_[at] = c.bond;
        reach_[at] = c.reach;
        ++at;
      }
  }
  y_search_.assign(view_y_.begin(), view_y_.begin() + static_cast<std::ptrdiff_t>(3 * n));
  last_search_ = evaluations_;
  ++stats_.searches;
  stats_.candidate_pairs = off_[n];
}

double Contact::node_forces(Model& m, bool energy, double* friction) {
  const std::size_t n = m.num_nodes;
  const double* y = view_y_.data();  // current positions: owned nodes, then remote ones
  const double* vol = view_vol_.data();
  const std::uint16_t* blk = view_block_.data();
  const std::uint8_t* intact = m.intact.data();
  const bool bonded = settings_->bonded;
  double* f = m.f.data();
  std::vector<double>& e = scratch_;
  if (energy) e.assign(n, 0.0);
  // Friction (see the header): the view's mid-step velocities and densities.
  const double dt = m.step_dt;
  const bool rubs = node_friction_ && dt > 0;
  const double* vel = view_v_.data();
  const double* rho = view_rho_.data();
  std::vector<double>& d = friction_scratch_;
  if (rubs) d.assign(n, 0.0);
#pragma omp parallel for schedule(dynamic, 1024) if (n > kSerialBelow)
  for (std::size_t i = 0; i < n; ++i) {
    if (off_[i] == off_[i + 1]) continue;
    const std::size_t bi = m.block[i];
    const double yi[3] = {y[3 * i], y[3 * i + 1], y[3 * i + 2]};
    double fx = 0, fy = 0, fz = 0, w = 0, rubbed = 0;
    for (std::uint64_t k = off_[i]; k < off_[i + 1]; ++k) {
      if (!bonded && bond_[k] != kNoBond && intact[bond_[k]]) continue;
      const std::size_t j = partner_[k];
      const double dx = y[3 * j] - yi[0], dy = y[3 * j + 1] - yi[1], dz = y[3 * j + 2] - yi[2];
      const double r2 = dx * dx + dy * dy + dz * dz, reach = reach_[k];
      if (r2 >= reach * reach || r2 == 0) continue;
      const double r = std::sqrt(r2);
      const double a = coef_[bi * nb_ + blk[j]] * vol[j] * (reach - r);
      const double s = a / r;
      fx -= s * dx;
      fy -= s * dy;
      fz -= s * dz;
      if (energy) w += 0.25 * a * (reach - r);  // half of the pair's A V_j (R - r)^2 / 2
      if (!rubs) continue;
      const double mu = mu_[bi * nb_ + blk[j]];
      if (mu == 0) continue;
      // From the pair's own data, each step symmetric in i and j (a product or sum of two
      // factors commutes; the negated differences at j's end are exact), so that both ends
      // compute the same friction force ft and w_t up to its sign, bitwise.
      const double nrm[3] = {dx / r, dy / r, dz / r};
      const double wv[3] = {vel[3 * i] - vel[3 * j], vel[3 * i + 1] - vel[3 * j + 1],
                            vel[3 * i + 2] - vel[3 * j + 2]};
      const double wn = wv[0] * nrm[0] + wv[1] * nrm[1] + wv[2] * nrm[2];
      const double wt[3] = {wv[0] - wn * nrm[0], wv[1] - wn * nrm[1], wv[2] - wn * nrm[2]};
      const double slip = std::sqrt(wt[0] * wt[0] + wt[1] * wt[1] + wt[2] * wt[2]);
      if (slip == 0) continue;
      const double normal = coef_[bi * nb_ + blk[j]] * (reach - r) * (vol[i] * vol[j]);
      const double mi = rho[i] * vol[i], mj = rho[j] * vol[j];
      const double stick = mi * mj / (mi + mj) * slip / dt;
      const double ft = std::min(mu * normal, stick);  // the pair's friction force (N)
      const double c = ft / slip / vol[i];
      fx -= c * wt[0];
      fy -= c * wt[1];
      fz -= c * wt[2];
      rubbed += 0.5 * ft * slip * dt;  // half of the pair's work, at each end
    }
    f[3 * i] += fx;
    f[3 * i + 1] += fy;
    f[3 * i + 2] += fz;
    if (energy) e[i] = w * vol[i];
    if (rubs) d[i] = rubbed;
  }
  if (rubs) *friction += par::reproducible_sum(d.data(), n);
  return energy ? deterministic_sum(n, [&](std::size_t i) { return e[i]; }) : 0.0;
}

}  // namespace peridot::contact
