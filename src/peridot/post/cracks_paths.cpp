#include "peridot/post/cracks_paths.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <queue>

namespace peridot::post::crack {

FrameCracks Extractor::run(const std::vector<double>& damage, double time, int frame) {
  FrameCracks out;
  out.frame = frame;
  out.time = time;
  const std::vector<double> m = cell_mean(g, damage);
  std::vector<std::uint8_t> d(m.size(), 0);
  for (std::size_t c = 0; c < m.size(); ++c)
    d[c] = g.body[c] && !excluded[c] && m[c] >= opt.threshold;
  fill_holes(g, d, static_cast<std::size_t>(r_hole_cells));
  remove_zones(d);
  // The damage that the band is made of (zones and initial damage left out), for the tips.
  std::vector<double> band(m.size(), 0.0);
  for (std::size_t c = 0; c < m.size(); ++c)
    if (d[c] || (g.body[c] && !excluded[c] && m[c] < opt.threshold)) band[c] = m[c];
  thin(g, d);
  std::vector<int> skel;
  for (std::size_t c = 0; c < d.size(); ++c)
    if (d[c]) skel.push_back(static_cast<int>(c));
  if (skel.empty()) {
    for (std::size_t s = 0; s < seeds->size(); ++s)
      out.tips.push_back({static_cast<int>(s), -1, (*seeds)[s], 0, 0});
    return out;
  }
  const double h = g.h;
  const std::array<int, 8> nbr = {1, -1, g.nx, -g.nx, g.nx + 1, g.nx - 1, -g.nx + 1, -g.nx - 1};
  const std::array<double, 8> wt = {
      h, h, h, h, std::sqrt(2.0) * h, std::sqrt(2.0) * h, std::sqrt(2.0) * h, std::sqrt(2.0) * h};

  // Multi-source shortest paths over the skeleton from the seeds' nearest skeleton cells.
  std::vector<double> dd(d.size(), kInf);
  std::vector<int> parent(d.size(), -1), owner(d.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  // Skeleton components (8-connected) and their sizes: a seed takes the largest component
  // within the attach distance (a crack rather than a fragment of the band), at its cell
  // nearest to the seed.
  std::vector<int> label(d.size(), -1), csize;
  {
    std::vector<int> stack;
    for (int s0 : skel) {
      if (label[s0] >= 0) continue;
      const int l = static_cast<int>(csize.size());
      csize.push_back(0);
      label[s0] = l;
      stack.assign(1, s0);
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        ++csize[l];
        for (int k = 0; k < 8; ++k) {
          const int e = c + nbr[k];
          if (d[e] && label[e] < 0) label[e] = l, stack.push_back(e);
        }
      }
    }
  }
  // A seed takes every skeleton component that comes within the attach distance and is at
  // least the prune length long (at the component's cell nearest to the seed); when none is
  // that long, the largest one within reach.
  std::vector<std::vector<int>> roots_of_seed;
  auto add_source = [&](std::size_t s) {
    const Vec3 p = (*seeds)[s];
    std::vector<std::pair<double, int>> nearest(csize.size(), {kInf, -1});
    for (int c : skel) {
      const double e = norm(g.point(c) - p);
      if (e <= opt.attach && e < nearest[label[c]].first) nearest[label[c]] = {e, c};
    }
    std::vector<int> roots;
    int largest = -1;
    for (std::size_t l = 0; l < csize.size(); ++l) {
      if (nearest[l].second < 0) continue;
      if (static_cast<double>(csize[l]) * h >= opt.prune) roots.push_back(nearest[l].second);
      if (largest < 0 || csize[l] > csize[label[largest]]) largest = nearest[l].second;
    }
    if (roots.empty() && largest >= 0) roots.push_back(largest);
    for (int r : roots) {
      const double e = norm(g.point(r) - p);
      if (e < dd[r]) {
        dd[r] = e;
        owner[r] = static_cast<int>(s);
        parent[r] = -1;
        pq.push({e, r});
      }
    }
    roots_of_seed.push_back(roots);
  };
  auto dijkstra = [&] {
    while (!pq.empty()) {
      auto [dc, c] = pq.top();
      pq.pop();
      if (dc > dd[c]) continue;
      for (int k = 0; k < 8; ++k) {
        const int e = c + nbr[k];
        if (!d[e]) continue;
        const double nd = dc + wt[k];
        if (nd < dd[e]) dd[e] = nd, parent[e] = c, owner[e] = owner[c], pq.push({nd, e});
      }
    }
  };
  for (std::size_t s = 0; s < seeds->size(); ++s) add_source(s);
  dijkstra();
  // Gaps: a component that no seed reached, at least the prune length long, whose nearest
  // cell lies within the attach distance of the end of a reached path continues that path
  // across the gap (a crack whose band dips below the threshold for a while). Nearest gaps
  // first, until none is left.
  while (true) {
    std::vector<char> has_child(d.size(), 0);
    for (int c : skel)
      if (owner[c] >= 0 && parent[c] >= 0) has_child[parent[c]] = 1;
    double best = opt.attach;
    int from = -1, to = -1;
    const int r = static_cast<int>(std::ceil(opt.attach / h));
    for (int c : skel) {
      if (owner[c] < 0 || has_child[c]) continue;  // the ends of reached paths
      const int i = c % g.nx, j = c / g.nx;
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny) continue;
          const int e = g.idx(ii, jj);
          if (!d[e] || owner[e] >= 0 || static_cast<double>(csize[label[e]]) * h < opt.prune)
            continue;
          const double gap = h * std::hypot(di, dj);
          if (gap < best) best = gap, from = c, to = e;
        }
    }
    if (to < 0) break;
    dd[to] = dd[from] + best;
    owner[to] = owner[from];
    parent[to] = from;
    pq.push({dd[to], to});
    dijkstra();
  }
  // Nucleation: skeleton parts that no seed reached and that are longer than the prune length.
  if (opt.nucleation) {
    std::vector<int> comp(d.size(), -1), stack;
    for (int s0 : skel) {
      if (owner[s0] >= 0 || comp[s0] >= 0) continue;
      std::vector<int> members;
      stack.assign(1, s0);
      comp[s0] = s0;
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        members.push_back(c);
        for (int k = 0; k < 8; ++k) {
          const int e = c + nbr[k];
          if (d[e] && comp[e] < 0) comp[e] = s0, stack.push_back(e);
        }
      }
      if (static_cast<double>(members.size()) * h < opt.prune) continue;
      // The cell nearest to the initial damage when it comes within the attach distance
      // (a crack that grew from a pre-crack no seed names), else nearest to the centroid.
      int best = -1;
      double bd = opt.attach;
      for (int c : members) {
        const int i = c % g.nx, j = c / g.nx;
        const int r = static_cast<int>(std::ceil(opt.attach / h));
        for (int dj = -r; dj <= r; ++dj)
          for (int di = -r; di <= r; ++di) {
            const int ii = i + di, jj = j + dj;
            if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny || !excluded[g.idx(ii, jj)]) continue;
            const double e = h * std::hypot(di, dj);
            if (e < bd) bd = e, best = c;
          }
      }
      if (best < 0) {
        Vec3 cen{};
        for (int c : members) cen = cen + g.point(c);
        cen = (1.0 / static_cast<double>(members.size())) * cen;
        double be = kInf;
        for (int c : members)
          if (norm(g.point(c) - cen) < be) be = norm(g.point(c) - cen), best = c;
      }
      seeds->push_back(g.point(best));
      origin->push_back("nucleation");
      add_source(seeds->size() - 1);
      dijkstra();
    }
  }

  // The trees: children, subtree heights (in order of decreasing distance), pruning.
  std::vector<int> order;
  for (int c : skel)
    if (owner[c] >= 0) order.push_back(c);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return dd[a] > dd[b] || (dd[a] == dd[b] && a > b); });
  std::vector<double> height(d.size(), 0.0);
  std::vector<std::vector<int>> kids(d.size());
  for (int c : order)
    if (parent[c] >= 0) {
      height[parent[c]] = std::max(height[parent[c]], height[c] + (dd[c] - dd[parent[c]]));
      kids[parent[c]].push_back(c);
    }
  std::vector<std::vector<int>> kept(d.size());
  for (int c : order) {
    auto& k = kids[c];
    if (k.empty()) continue;
    std::sort(k.begin(), k.end(), [&](int a, int b) {
      return height[a] > height[b] || (height[a] == height[b] && a < b);
    });
    kept[c].push_back(k[0]);  // the longest continues
    for (std::size_t q = 1; q < k.size(); ++q)
      if (height[k[q]] + (dd[k[q]] - dd[c]) >= opt.prune) kept[c].push_back(k[q]);
  }

  // Branches: chains between the seed, forks and leaves.
  const double merge = std::max(2 * h, 0.5 * opt.prune);
  auto polyline_length = [](const std::vector<Vec3>& p) {
    double L = 0;
    for (std::size_t q = 1; q < p.size(); ++q) L += norm(p[q] - p[q - 1]);
    return L;
  };
  for (std::size_t s = 0; s < seeds->size(); ++s) {
    std::vector<int> roots;
    for (int r : roots_of_seed[s])
      if (owner[r] == static_cast<int>(s) && parent[r] < 0) roots.push_back(r);
    if (roots.empty()) {
      out.tips.push_back({static_cast<int>(s), -1, (*seeds)[s], 0, 0});
      continue;
    }
    struct Todo {
      int start;          // first cell of the chain
      int parent_branch;  // index in `br`, -1: the seed
      Vec3 from;          // the chain's first point (seed or fork)
    };
    struct ForkAt {
      Vec3 at;
      int parent;
      std::vector<int> children;
    };
    std::vector<Branch> br;
    std::vector<ForkAt> forks;
    std::vector<Todo> todo;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) todo.push_back({*it, -1, (*seeds)[s]});
    while (!todo.empty()) {
      const Todo t = todo.back();
      todo.pop_back();
      Branch b;
      b.seed = static_cast<int>(s);
      b.parent = t.parent_branch;
      b.points.push_back(t.from);
      int c = t.start;
      while (true) {
        b.points.push_back(g.point(c));
        if (kept[c].size() != 1) break;
        c = kept[c][0];
      }
      if (norm(b.points[1] - b.points[0]) < 1e-12 * h) b.points.erase(b.points.begin());
      b.tip = kept[c].empty();
      if (b.tip) extend_tip(band, b.points);
      // A short chain that ends at a fork is part of the fork: its children leave its start
      // (from the seed itself: a crack that runs both ways from a nucleation site).
      const bool fold = !b.tip && polyline_length(b.points) < merge;
      int id = b.parent;
      if (!fold) {
        id = static_cast<int>(br.size());
        br.push_back(b);
      }
      if (!b.tip) {
        const Vec3 at = fold ? t.from : b.points.back();
        int f = -1;
        for (std::size_t q = 0; q < forks.size(); ++q)
          if (forks[q].parent == id && norm(forks[q].at - at) == 0) f = static_cast<int>(q);
        if (f < 0 && id >= 0) {
          forks.push_back({at, id, {}});
          f = static_cast<int>(forks.size()) - 1;
        }
        for (auto it = kept[c].rbegin(); it != kept[c].rend(); ++it) todo.push_back({*it, id, at});
      }
    }
    for (std::size_t q = 0; q < br.size(); ++q)
      for (auto& f : forks)
        if (br[q].parent == f.parent && norm(br[q].points.front() - f.at) == 0)
          f.children.push_back(static_cast<int>(q));
    // Thinning moves a fork off the crack lines' meeting point: put it where the lines fitted
    // to its branches (away from the fork) meet, in the least-squares sense.
    const double lo = 0.5 * opt.prune, hi = lo + std::max(opt.prune, 6 * h);
    for (auto& f : forks) {
      if (f.children.size() < 2) continue;
      double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
      int lines = 0;
      std::vector<int> members = f.children;
      members.push_back(f.parent);
      for (int q : members) {
        std::vector<Vec3> sel;
        for (const Vec3& p : br[q].points) {
          const double e = norm(p - f.at);
          if (e >= lo && e <= hi) sel.push_back(p);
        }
        if (sel.size() < 3) continue;
        const Vec3 t = fit_direction(g, sel, 0, sel.size() - 1);
        Vec3 cen{};
        for (const Vec3& p : sel) cen = cen + p;
        cen = (1.0 / static_cast<double>(sel.size())) * cen;
        const double tu = t[g.u], tv = t[g.v];
        const double m11 = 1 - tu * tu, m12 = -tu * tv, m22 = 1 - tv * tv;
        a11 += m11, a12 += m12, a22 += m22;
        b1 += m11 * cen[g.u] + m12 * cen[g.v];
        b2 += m12 * cen[g.u] + m22 * cen[g.v];
        ++lines;
      }
      const double det = a11 * a22 - a12 * a12;
      if (lines < 2 || !(std::abs(det) > 1e-6)) continue;
      Vec3 at = f.at;
      at[g.u] = (a22 * b1 - a12 * b2) / det;
      at[g.v] = (a11 * b2 - a12 * b1) / det;
      if (norm(at - f.at) > lo) continue;
      br[f.parent].points.back() = at;
      for (int q : f.children) br[q].points.front() = at;
      f.at = at;
    }
    // Polylines, angles and lengths.
    std::vector<double> base(br.size(), 0.0);
    const int offset = static_cast<int>(out.branches.size());
    for (std::size_t q = 0; q < br.size(); ++q) {
      Branch& b = br[q];
      std::vector<std::size_t> keep = {0};
      simplify(b.points, 0, b.points.size() - 1, opt.simplify, keep);
      keep.push_back(b.points.size() - 1);
      if (keep.size() == 2 && keep[0] == keep[1]) keep.pop_back();
      for (std::size_t k = 0; k + 1 < keep.size(); ++k) {
        Segment sg;
        sg.a = b.points[keep[k]];
        sg.b = b.points[keep[k + 1]];
        sg.length = norm(sg.b - sg.a);
        const std::size_t from = k == 0 && b.parent < 0 && keep[1] >= 3 ? 1 : keep[k];
        angles(g, fit_direction(g, b.points, from, keep[k + 1]), opt.direction, sg.angle_deg,
               sg.signed_angle_deg);
        b.length += sg.length;
        b.segments.push_back(sg);
      }
      // The seed is where the crack started, not a point of the band: the fitted lines leave
      // it out when the band gives enough points of its own.
      const std::size_t first = b.parent < 0 && b.points.size() >= 4 ? 1 : 0;
      if (b.points.size() >= 2) {
        angles(g, fit_direction(g, b.points, first, b.points.size() - 1), opt.direction,
               b.angle_deg, b.signed_angle_deg);
        double dummy;
        angles(g, b.points.back() - b.points.front(), opt.direction, b.chord_angle_deg, dummy);
        if (norm(b.points.back() - b.points.front()) == 0) b.chord_angle_deg = 0;
        // Initial angle: the points within initial_length of the start (along the path).
        std::size_t last = first + 1;
        double along = 0;
        for (std::size_t k = 1; k < b.points.size(); ++k) {
          along += norm(b.points[k] - b.points[k - 1]);
          if (along > opt.initial_length) break;
          last = std::max(last, k);
        }
        last = std::min(last, b.points.size() - 1);
        angles(g, fit_direction(g, b.points, last > first ? first : 0, last), opt.direction,
               b.initial_angle_deg, b.initial_signed_angle_deg);
      }
      if (b.parent >= 0) base[q] = base[b.parent] + br[b.parent].length;
      if (b.tip)
        out.tips.push_back({static_cast<int>(s), -1, b.points.back(), base[q] + b.length, 0});
      b.id = offset + static_cast<int>(q);
      if (b.parent >= 0) b.parent += offset;
      out.branches.push_back(b);
    }
    for (const auto& f : forks)
      if (f.children.size() >= 2)
        out.forks.push_back({static_cast<int>(s), f.at, static_cast<int>(f.children.size())});
  }
  return out;
}

}  // namespace peridot::post::crack
