#include "peridot/post/cracks_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "peridot/core/error.hpp"

namespace peridot::post::crack {

int auto_normal(const std::vector<double>& x) {
  Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (std::size_t i = 0; i < x.size() / 3; ++i) {
    const Vec3 p{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    lo = min(lo, p);
    hi = max(hi, p);
  }
  const Vec3 ext = hi - lo;
  if (ext.z == 0) return 2;
  int w = 0;
  for (int a = 1; a < 3; ++a)
    if (ext[a] < ext[w]) w = a;
  return w;
}

double estimate_spacing(const std::vector<double>& x, int u, int v) {
  const std::size_t n = x.size() / 3;
  if (n < 2) return 1;
  double lo_u = kInf, hi_u = -kInf, lo_v = kInf, hi_v = -kInf;
  for (std::size_t i = 0; i < n; ++i) {
    lo_u = std::min(lo_u, x[3 * i + u]), hi_u = std::max(hi_u, x[3 * i + u]);
    lo_v = std::min(lo_v, x[3 * i + v]), hi_v = std::max(hi_v, x[3 * i + v]);
  }
  const double ext = std::max(hi_u - lo_u, hi_v - lo_v);
  const double tiny = 1e-9 * std::max(ext, 1e-300);
  // Cell of the hash grid: about 4 nodes per cell on average over the bounding box.
  double area = std::max((hi_u - lo_u) * (hi_v - lo_v), ext * ext * 1e-6);
  double cs = std::sqrt(4 * area / static_cast<double>(n));
  if (!(cs > 0)) return 1;
  const long gx = static_cast<long>((hi_u - lo_u) / cs) + 1,
             gy = static_cast<long>((hi_v - lo_v) / cs) + 1;
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(gx * gy));
  auto key = [&](std::size_t i, long& a, long& b) {
    a = std::min(gx - 1, static_cast<long>((x[3 * i + u] - lo_u) / cs));
    b = std::min(gy - 1, static_cast<long>((x[3 * i + v] - lo_v) / cs));
  };
  for (std::size_t i = 0; i < n; ++i) {
    long a, b;
    key(i, a, b);
    cells[static_cast<std::size_t>(b * gx + a)].push_back(i);
  }
  std::vector<double> d;
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  for (std::size_t i = 0; i < n; i += stride) {
    long a, b;
    key(i, a, b);
    double best = kInf;
    for (long r = 1; r < 64 && best == kInf; ++r)
      for (long bb = std::max(0L, b - r); bb <= std::min(gy - 1, b + r); ++bb)
        for (long aa = std::max(0L, a - r); aa <= std::min(gx - 1, a + r); ++aa)
          for (std::size_t j : cells[static_cast<std::size_t>(bb * gx + aa)]) {
            const double dd = std::hypot(x[3 * j + u] - x[3 * i + u], x[3 * j + v] - x[3 * i + v]);
            if (dd > tiny) best = std::min(best, dd);
          }
    if (best < kInf) d.push_back(best);
  }
  if (d.empty()) return 1;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

Grid make_grid(const std::vector<double>& x, int w, double h) {
  Grid g;
  g.w = w;
  g.u = w == 0 ? 1 : 0;
  g.v = w == 2 ? 1 : 2;
  g.h = h;
  const std::size_t n = x.size() / 3;
  double hi_u = -kInf, hi_v = -kInf, lo_w = kInf, hi_w = -kInf;
  g.u0 = kInf, g.v0 = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    g.u0 = std::min(g.u0, x[3 * i + g.u]), hi_u = std::max(hi_u, x[3 * i + g.u]);
    g.v0 = std::min(g.v0, x[3 * i + g.v]), hi_v = std::max(hi_v, x[3 * i + g.v]);
    lo_w = std::min(lo_w, x[3 * i + g.w]), hi_w = std::max(hi_w, x[3 * i + g.w]);
  }
  if (n == 0) g.u0 = g.v0 = hi_u = hi_v = lo_w = hi_w = 0;
  g.wmid = 0.5 * (lo_w + hi_w);
  g.nx = static_cast<int>(std::floor((hi_u - g.u0) / h + 0.5)) + 3;
  g.ny = static_cast<int>(std::floor((hi_v - g.v0) / h + 0.5)) + 3;
  if (static_cast<double>(g.nx) * g.ny > 4e8)
    throw InputError(
        fmt::format("the crack grid would have {} x {} cells: the spacing {} is too "
                    "small for the model (give --spacing)",
                    g.nx, g.ny, h));
  g.cell_of.resize(n);
  g.count.assign(static_cast<std::size_t>(g.nx * g.ny), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int c = g.cell({x[3 * i], x[3 * i + 1], x[3 * i + 2]});
    g.cell_of[i] = c;
    ++g.count[c];
  }
  // The body: cells with a node, and empty cells mostly surrounded by such (jittered lattices).
  g.body.assign(g.count.size(), 0);
  for (std::size_t c = 0; c < g.count.size(); ++c) g.body[c] = g.count[c] > 0;
  for (int j = 1; j < g.ny - 1; ++j)
    for (int i = 1; i < g.nx - 1; ++i) {
      const int c = g.idx(i, j);
      if (g.count[c]) continue;
      int k = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) k += g.count[g.idx(i + di, j + dj)] > 0;
      if (k >= 5) g.body[c] = 1;
    }
  return g;
}

std::vector<double> cell_mean(const Grid& g, const std::vector<double>& f) {
  std::vector<double> sum(g.count.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) sum[g.cell_of[i]] += f[i];
  std::vector<double> m(g.count.size(), 0.0);
  for (std::size_t c = 0; c < m.size(); ++c)
    if (g.count[c]) m[c] = sum[c] / g.count[c];
  for (int j = 1; j < g.ny - 1; ++j)
    for (int i = 1; i < g.nx - 1; ++i) {
      const int c = g.idx(i, j);
      if (g.count[c] || !g.body[c]) continue;
      double s = 0;
      int k = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int d = g.idx(i + di, j + dj);
          if (g.count[d]) s += m[d], ++k;
        }
      m[c] = k ? s / k : 0;
    }
  return m;
}

void fill_holes(const Grid& g, std::vector<std::uint8_t>& d, std::size_t max_cells) {
  std::vector<int> comp(d.size(), -1);
  std::vector<int> stack, members;
  int label = 0;
  for (std::size_t s = 0; s < d.size(); ++s) {
    if (d[s] || comp[s] >= 0) continue;
    bool border = false;
    members.clear();
    stack.assign(1, static_cast<int>(s));
    comp[s] = label;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      members.push_back(c);
      const int i = c % g.nx, j = c / g.nx;
      if (i == 0 || j == 0 || i == g.nx - 1 || j == g.ny - 1) {
        border = true;
        continue;
      }
      for (int nb : {c - 1, c + 1, c - g.nx, c + g.nx})
        if (!d[nb] && comp[nb] < 0) comp[nb] = label, stack.push_back(nb);
    }
    if (!border && members.size() <= max_cells)
      for (int c : members) d[c] = 1;
    ++label;
  }
}

void thin(const Grid& g, std::vector<std::uint8_t>& img) {
  std::vector<int> del;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      del.clear();
      for (int j = 1; j < g.ny - 1; ++j)
        for (int i = 1; i < g.nx - 1; ++i) {
          const int c = g.idx(i, j);
          if (!img[c]) continue;
          // P2..P9: N, NE, E, SE, S, SW, W, NW.
          const int p[8] = {img[g.idx(i, j + 1)], img[g.idx(i + 1, j + 1)],
                            img[g.idx(i + 1, j)], img[g.idx(i + 1, j - 1)],
                            img[g.idx(i, j - 1)], img[g.idx(i - 1, j - 1)],
                            img[g.idx(i - 1, j)], img[g.idx(i - 1, j + 1)]};
          const int b = p[0] + p[1] + p[2] + p[3] + p[4] + p[5] + p[6] + p[7];
          if (b < 2 || b > 6) continue;
          int a = 0;
          for (int k = 0; k < 8; ++k) a += (!p[k] && p[(k + 1) % 8]);
          if (a != 1) continue;
          if (pass == 0 ? (p[0] * p[2] * p[4] == 0 && p[2] * p[4] * p[6] == 0)
                        : (p[0] * p[2] * p[6] == 0 && p[0] * p[4] * p[6] == 0))
            del.push_back(c);
        }
      for (int c : del) img[c] = 0;
      changed = changed || !del.empty();
    }
  }
}

std::vector<double> distance_to(const Grid& g, const std::vector<std::uint8_t>& src) {
  std::vector<double> dist(src.size());
  for (std::size_t c = 0; c < src.size(); ++c) dist[c] = src[c] ? 0 : kInf;
  const double s2 = std::sqrt(2.0);
  for (int j = 1; j < g.ny - 1; ++j)
    for (int i = 1; i < g.nx - 1; ++i) {
      double& x = dist[g.idx(i, j)];
      x = std::min({x, dist[g.idx(i - 1, j)] + 1, dist[g.idx(i, j - 1)] + 1,
                    dist[g.idx(i - 1, j - 1)] + s2, dist[g.idx(i + 1, j - 1)] + s2});
    }
  for (int j = g.ny - 2; j >= 1; --j)
    for (int i = g.nx - 2; i >= 1; --i) {
      double& x = dist[g.idx(i, j)];
      x = std::min({x, dist[g.idx(i + 1, j)] + 1, dist[g.idx(i, j + 1)] + 1,
                    dist[g.idx(i + 1, j + 1)] + s2, dist[g.idx(i - 1, j + 1)] + s2});
    }
  return dist;
}

std::vector<double> distance_to_background(const Grid& g, const std::vector<std::uint8_t>& d) {
  std::vector<std::uint8_t> bg(d.size());
  for (std::size_t c = 0; c < d.size(); ++c) bg[c] = !d[c];
  return distance_to(g, bg);
}

std::vector<std::uint8_t> damage_zones(const Grid& g, const std::vector<std::uint8_t>& d,
                                       double r) {
  const auto dist = distance_to_background(g, d);
  std::vector<std::uint8_t> core(d.size());
  for (std::size_t c = 0; c < d.size(); ++c) core[c] = dist[c] > r;
  const auto near = distance_to(g, core);
  std::vector<std::uint8_t> zone(d.size());
  // Back out by r and three cells more, so that no rim of the zone is left as a thin band.
  for (std::size_t c = 0; c < d.size(); ++c) zone[c] = d[c] && near[c] <= r + 3;
  return zone;
}

void angles(const Grid& g, Vec3 t, Vec3 d, double& unsigned_deg, double& signed_deg) {
  const double a = std::atan2(t[g.v], t[g.u]) - std::atan2(d[g.v], d[g.u]);
  double s = a * 180 / kPi;
  while (s > 180) s -= 360;
  while (s <= -180) s += 360;
  // The plane's normal is u x v; for the xy plane that is +z, for yz +x, for xz -y.
  if (g.w == 1) s = -s;
  signed_deg = s;
  unsigned_deg = std::abs(s);
}

Vec3 fit_direction(const Grid& g, const std::vector<Vec3>& pts, std::size_t a, std::size_t b) {
  double mu = 0, mv = 0;
  const double k = static_cast<double>(b - a + 1);
  for (std::size_t i = a; i <= b; ++i) mu += pts[i][g.u], mv += pts[i][g.v];
  mu /= k, mv /= k;
  double suu = 0, svv = 0, suv = 0;
  for (std::size_t i = a; i <= b; ++i) {
    const double du = pts[i][g.u] - mu, dv = pts[i][g.v] - mv;
    suu += du * du, svv += dv * dv, suv += du * dv;
  }
  const double th = 0.5 * std::atan2(2 * suv, suu - svv);
  Vec3 t;
  t[g.u] = std::cos(th);
  t[g.v] = std::sin(th);
  if (dot(t, pts[b] - pts[a]) < 0) t = -1.0 * t;
  return t;
}

void simplify(const std::vector<Vec3>& p, std::size_t a, std::size_t b, double tol,
              std::vector<std::size_t>& keep) {
  if (b <= a + 1) return;
  const Vec3 ab = p[b] - p[a];
  const double L = norm(ab);
  double worst = -1;
  std::size_t at = a;
  for (std::size_t i = a + 1; i < b; ++i) {
    const double d = L > 0 ? norm(cross(ab, p[i] - p[a])) / L : norm(p[i] - p[a]);
    if (d > worst) worst = d, at = i;
  }
  if (worst > tol) {
    simplify(p, a, at, tol, keep);
    keep.push_back(at);
    simplify(p, at, b, tol, keep);
  }
}

}  // namespace peridot::post::crack
