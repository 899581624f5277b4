#include "peridot/post/cracks.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>

#include "peridot/core/error.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/frames.hpp"

namespace peridot::post {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The analysis plane: axes u, v and the normal w (indices 0..2), and the grid on it.
struct Grid {
  int u = 0, v = 1, w = 2;
  double h = 1;
  double u0 = 0, v0 = 0, wmid = 0;  // cell (1, 1) is centred at (u0, v0); cells 0 and n-1 pad
  int nx = 0, ny = 0;
  std::vector<int> cell_of;  // per node
  std::vector<int> count;    // nodes per cell
  std::vector<std::uint8_t> body;

  int idx(int i, int j) const { return j * nx + i; }
  Vec3 point(int c) const {
    Vec3 p;
    p[u] = u0 + (c % nx - 1) * h;
    p[v] = v0 + (c / nx - 1) * h;
    p[w] = wmid;
    return p;
  }
  // Cell containing a point, or -1 outside the grid.
  int cell(Vec3 p) const {
    const int i = static_cast<int>(std::floor((p[u] - u0) / h + 0.5)) + 1;
    const int j = static_cast<int>(std::floor((p[v] - v0) / h + 0.5)) + 1;
    if (i < 0 || j < 0 || i >= nx || j >= ny) return -1;
    return idx(i, j);
  }
  bool in_body(Vec3 p) const {
    const int c = cell(p);
    return c >= 0 && body[c];
  }
};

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

// Median distance from a node to its nearest distinct neighbour in the plane (a hash grid).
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

// Cell means of a node field; empty body cells take the mean of their non-empty neighbours.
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

// Fills the 4-connected components of background not connected to the grid's border whose
// size is at most max_cells.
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

// Zhang-Suen thinning (the border cells are background).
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

// Chamfer distance (in cells) to the nearest cell where src is set.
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

// Chamfer distance (in cells) to the nearest background cell.
std::vector<double> distance_to_background(const Grid& g, const std::vector<std::uint8_t>& d) {
  std::vector<std::uint8_t> bg(d.size());
  for (std::size_t c = 0; c < d.size(); ++c) bg[c] = !d[c];
  return distance_to(g, bg);
}

// Damage zones: the parts of the band that hold a disc of radius r (in cells), i.e. the
// morphological opening of the band by that disc. They are wider than a crack.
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

// Angles of a direction t in the plane against the reference direction d (both in the plane).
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

// Unit direction of the least-squares line through pts[a..b], oriented from pts[a] to pts[b].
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

// Douglas-Peucker: indices of the kept vertices.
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

struct Extractor {
  const Grid& g;
  CrackOptions opt;
  std::vector<std::uint8_t> excluded;
  std::vector<Vec3>* seeds;
  std::vector<std::string>* origin;
  double r_hole_cells = 0;

  void remove_zones(std::vector<std::uint8_t>& d) const {
    if (!(opt.zone > 0)) return;
    const auto zone = damage_zones(g, d, opt.zone / g.h);
    for (std::size_t c = 0; c < d.size(); ++c)
      if (zone[c]) d[c] = 0;
  }

  // Bilinear interpolation of a cell field at a point of the plane.
  double interp(const std::vector<double>& f, Vec3 p) const {
    const double x = (p[g.u] - g.u0) / g.h + 1, y = (p[g.v] - g.v0) / g.h + 1;
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    if (i < 0 || j < 0 || i + 1 >= g.nx || j + 1 >= g.ny) return 0;
    const double fx = x - i, fy = y - j;
    return (1 - fy) * ((1 - fx) * f[g.idx(i, j)] + fx * f[g.idx(i + 1, j)]) +
           fy * ((1 - fx) * f[g.idx(i, j + 1)] + fx * f[g.idx(i + 1, j + 1)]);
  }

  // From p along the unit direction t: the distance to where the interpolated damage falls
  // below the threshold (bisected to 1/1000 of a cell), and whether the body ended first.
  std::pair<double, bool> to_contour(const std::vector<double>& f, Vec3 p, Vec3 t) const {
    const double step = g.h / 4, limit = opt.attach + 4 * opt.zone + 10 * g.h;
    // A dip below the threshold shorter than 1.5 cells (noise, a missing node) is crossed.
    double a = 0;  // last position at or above the threshold
    for (double s = step; s <= limit && s - a <= 1.5 * g.h; s += step) {
      const Vec3 q = p + s * t;
      if (!g.in_body(q)) {
        if (s - a <= step + 1e-12 * g.h) return {a, true};
        break;
      }
      if (interp(f, q) >= opt.threshold) a = s;
    }
    double lo = a, hi = a + step;
    while (hi - lo > 1e-3 * g.h) {
      const double mid = 0.5 * (lo + hi);
      (interp(f, p + mid * t) < opt.threshold ? hi : lo) = mid;
    }
    return {0.5 * (lo + hi), false};
  }

  // Thinning stops short of the band's end. The tip is the centre of the band's end cap: from
  // the skeleton's last cell along the branch's direction to the damage contour, less the
  // band's half-width measured a little behind; at the body's edge, the edge.
  void extend_tip(const std::vector<double>& f, std::vector<Vec3>& pts) const {
    const std::size_t n = pts.size();
    if (n < 3) return;
    const std::size_t back = std::min<std::size_t>(
        n - 1, static_cast<std::size_t>(std::ceil(2 * opt.zone / g.h)) / 2 + 3);
    const Vec3 t = fit_direction(g, pts, n - 1 - back, n - 1);
    Vec3 nrm;
    nrm[g.u] = -t[g.v];
    nrm[g.v] = t[g.u];
    const Vec3 p = pts[n - 1];
    const auto [reach, edge] = to_contour(f, p, t);
    const Vec3 b = pts[n - 1 - back / 2];
    const double half = 0.5 * (to_contour(f, b, nrm).first + to_contour(f, b, -1.0 * nrm).first);
    const double ahead = edge ? reach : reach - half;
    if (ahead > 1e-3 * g.h) pts.push_back(p + ahead * t);
  }

  FrameCracks run(const std::vector<double>& damage, double time, int frame) {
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
              if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny || !excluded[g.idx(ii, jj)])
                continue;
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
      for (auto it = roots.rbegin(); it != roots.rend(); ++it)
        todo.push_back({*it, -1, (*seeds)[s]});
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
          for (auto it = kept[c].rbegin(); it != kept[c].rend(); ++it)
            todo.push_back({*it, id, at});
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
};

void check_options(const CrackOptions& o) {
  if (!(o.threshold > 0 && o.threshold <= 1))
    throw InputError(fmt::format("--threshold: expected a damage in (0, 1], got {}", o.threshold));
  if (!(norm(o.direction) > 0)) throw InputError("--direction: the direction is zero");
  if (o.fit_frames < 2)
    throw InputError(fmt::format("--fit-frames: expected at least 2, got {}", o.fit_frames));
}

}  // namespace

CrackHistory analyze_cracks(const std::vector<double>& positions,
                            const std::vector<std::vector<double>>& damage,
                            const std::vector<double>& times, const CrackOptions& options,
                            const std::vector<double>* initial) {
  check_options(options);
  CrackOptions opt = options;
  CrackHistory hist;
  const std::size_t n = positions.size() / 3;
  for (std::size_t k = 0; k < damage.size(); ++k)
    if (damage[k].size() != n)
      throw InputError(
          fmt::format("frame {}: {} damage values for {} nodes", k, damage[k].size(), n));
  const int w = opt.plane_normal >= 0 ? opt.plane_normal : auto_normal(positions);
  const int u = w == 0 ? 1 : 0, v = w == 2 ? 1 : 2;
  if (!(opt.spacing > 0)) opt.spacing = estimate_spacing(positions, u, v);
  if (!(opt.horizon > 0)) opt.horizon = 3 * opt.spacing;
  const Grid g = make_grid(positions, w, opt.spacing);
  // The direction in the plane.
  opt.direction[w] = 0;
  if (!(norm(opt.direction) > 0))
    throw InputError("--direction: the direction is normal to the analysis plane");
  opt.direction = (1.0 / norm(opt.direction)) * opt.direction;
  if (!(opt.attach > 0)) opt.attach = 2 * opt.horizon + 2 * opt.spacing;
  if (!(opt.simplify > 0)) opt.simplify = 2 * opt.spacing;
  if (opt.zone == 0) opt.zone = 2 * opt.horizon;
  if (!(opt.initial_length > 0)) opt.initial_length = 5 * opt.horizon;

  Extractor ex{g, opt, std::vector<std::uint8_t>(g.count.size(), 0), &hist.seeds, &hist.seed_origin,
               0};
  if (initial && initial->size() != n)
    throw InputError(fmt::format("initial damage: {} values for {} nodes", initial->size(), n));
  if (opt.exclude_initial && (initial || !damage.empty())) {
    const auto m0 = cell_mean(g, initial ? *initial : damage[0]);
    for (std::size_t c = 0; c < m0.size(); ++c) ex.excluded[c] = g.body[c] && m0[c] > 0;
  }
  // Holes: up to a disc of the horizon's radius.
  ex.r_hole_cells = kPi * (opt.horizon / opt.spacing) * (opt.horizon / opt.spacing);
  // Prune length: twice the band's typical half-width plus two cells, from the last frame's band
  // (the widest), unless given.
  if (!(opt.prune > 0)) {
    double r = opt.horizon;
    if (!damage.empty()) {
      const auto m = cell_mean(g, damage.back());
      std::vector<std::uint8_t> d(m.size());
      for (std::size_t c = 0; c < m.size(); ++c)
        d[c] = g.body[c] && !ex.excluded[c] && m[c] >= opt.threshold;
      fill_holes(g, d, static_cast<std::size_t>(ex.r_hole_cells));
      ex.opt = opt;
      ex.remove_zones(d);
      const auto dist = distance_to_background(g, d);
      thin(g, d);
      std::vector<double> half;
      for (std::size_t c = 0; c < d.size(); ++c)
        if (d[c]) half.push_back(dist[c] * opt.spacing);
      if (!half.empty()) {
        std::nth_element(half.begin(), half.begin() + static_cast<long>(half.size() / 2),
                         half.end());
        r = half[half.size() / 2];
      }
    }
    opt.prune = 2 * r + 2 * opt.spacing;
  }
  ex.opt = opt;
  for (const Vec3& s : opt.seeds) {
    Vec3 p = s;
    p[w] = g.wmid;
    hist.seeds.push_back(p);
    hist.seed_origin.push_back("option");
  }
  hist.spacing = opt.spacing;
  hist.horizon = opt.horizon;
  hist.prune = opt.prune;
  hist.attach = opt.attach;
  hist.simplify = opt.simplify;
  hist.zone = opt.zone;
  hist.plane_normal = w;

  for (std::size_t k = 0; k < damage.size(); ++k)
    hist.frames.push_back(
        ex.run(damage[k], k < times.size() ? times[k] : 0.0, static_cast<int>(k)));

  // Tip tracks: greedy nearest matching to the previous frame's tips of the same seed, no
  // further than the attach distance (a farther tip is another crack's).
  int tracks = 0;
  std::vector<Tip> prev;
  for (auto& fr : hist.frames) {
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    for (std::size_t a = 0; a < fr.tips.size(); ++a)
      for (std::size_t b = 0; b < prev.size(); ++b)
        if (fr.tips[a].seed == prev[b].seed &&
            norm(fr.tips[a].position - prev[b].position) <= opt.attach)
          pairs.emplace_back(norm(fr.tips[a].position - prev[b].position), a, b);
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> used_a(fr.tips.size(), 0), used_b(prev.size(), 0);
    for (auto [dist, a, b] : pairs)
      if (!used_a[a] && !used_b[b]) used_a[a] = used_b[b] = 1, fr.tips[a].track = prev[b].track;
    for (auto& t : fr.tips)
      if (t.track < 0) t.track = tracks++;
    prev = fr.tips;
  }
  // Speeds: slope of length over time over fit_frames frames of the same track, centred.
  for (std::size_t k = 0; k < hist.frames.size(); ++k)
    for (auto& t : hist.frames[k].tips) {
      std::vector<std::pair<double, double>> pts;
      const int half = opt.fit_frames / 2;
      int lo = static_cast<int>(k) - half, hi = lo + opt.fit_frames - 1;
      const int last = static_cast<int>(hist.frames.size()) - 1;
      if (lo < 0) hi -= lo, lo = 0;
      if (hi > last) lo -= hi - last, hi = last;
      lo = std::max(lo, 0);
      for (int q = lo; q <= hi; ++q)
        for (const auto& o : hist.frames[q].tips)
          if (o.track == t.track) pts.emplace_back(hist.frames[q].time, o.length);
      if (pts.size() < 2) continue;
      double mt = 0, ml = 0;
      for (auto [a, b] : pts) mt += a, ml += b;
      mt /= static_cast<double>(pts.size()), ml /= static_cast<double>(pts.size());
      double stt = 0, stl = 0;
      for (auto [a, b] : pts) stt += (a - mt) * (a - mt), stl += (a - mt) * (b - ml);
      t.speed = stt > 0 ? stl / stt : 0;
    }
  // Branching events: forks with no fork of the same seed near them in the previous frame.
  std::vector<Fork> before;
  for (const auto& fr : hist.frames) {
    for (const auto& f : fr.forks) {
      bool seen = false;
      for (const auto& b : before)
        seen = seen || (b.seed == f.seed && norm(b.position - f.position) <= opt.prune);
      for (const auto& e : hist.events)
        seen = seen || (e.seed == f.seed && norm(e.position - f.position) <= opt.prune);
      if (!seen) hist.events.push_back({f.seed, fr.frame, fr.time, f.position});
    }
    before = fr.forks;
  }
  return hist;
}

std::optional<DeckHints> read_deck_hints(const fs::path& log_txt) {
  std::ifstream in(log_txt);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string marker = "# resolved deck";
  const auto at = text.find(marker);
  if (at == std::string::npos) return std::nullopt;
  DeckHints hints;
  try {
    const YAML::Node deck = YAML::Load(text.substr(at));
    auto vec = [](const YAML::Node& n) {
      return Vec3{n[0].as<double>(), n[1].as<double>(), n.size() > 2 ? n[2].as<double>() : 0.0};
    };
    if (deck["discretization"] && deck["discretization"]["spacing"])
      hints.spacing = deck["discretization"]["spacing"].as<double>();
    if (deck["blocks"])
      for (const auto& b : deck["blocks"]) {
        if (b["spacing"])
          hints.spacing = hints.spacing > 0 ? std::min(hints.spacing, b["spacing"].as<double>())
                                            : b["spacing"].as<double>();
        if (b["horizon"]) hints.horizon = std::max(hints.horizon, b["horizon"].as<double>());
      }
    if (deck["precracks"])
      for (const auto& p : deck["precracks"]) {
        if (p["rectangle"]) {
          const auto& r = p["rectangle"];
          hints.precracks.push_back({vec(r["corner"]), vec(r["edge1"]), vec(r["edge2"])});
        } else if (p["segment"]) {
          const Vec3 a = vec(p["segment"]["start"]), b = vec(p["segment"]["end"]);
          hints.precracks.push_back({Vec3{a.x, a.y, -1}, b - a, Vec3{0, 0, 2}});
        }
      }
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: the resolved deck after '{}' is not valid YAML: {}",
                                 log_txt.string(), marker, e.what()));
  }
  return hints;
}

std::vector<Vec3> precrack_tips(const std::vector<double>& positions,
                                const std::vector<std::array<Vec3, 3>>& precracks, int plane_normal,
                                double spacing) {
  const int w = plane_normal >= 0 ? plane_normal : auto_normal(positions);
  const Grid g = make_grid(positions, w, spacing);
  std::vector<Vec3> tips;
  for (const auto& [c, e1, e2] : precracks) {
    // The trace in the plane: the corners projected, the segment between the two extreme ones.
    std::array<Vec3, 4> q = {c, c + e1, c + e2, c + e1 + e2};
    for (auto& p : q) p[w] = g.wmid;
    std::size_t a = 0, b = 1;
    double best = -1;
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = i + 1; j < 4; ++j)
        if (norm(q[i] - q[j]) > best) best = norm(q[i] - q[j]), a = i, b = j;
    if (best < spacing) continue;
    const Vec3 t = (1.0 / best) * (q[b] - q[a]);
    for (auto [end, dir] : {std::pair{q[a], -1.0 * t}, std::pair{q[b], t}}) {
      // Clip the end to the body (walk back along the trace), then ask for material beyond it.
      Vec3 p = end;
      double walked = 0;
      while (!g.in_body(p) && walked < best) p = p - 0.5 * spacing * dir, walked += 0.5 * spacing;
      if (walked >= best || walked > 0) continue;  // the trace leaves the body there: no tip
      if (g.in_body(p + 2 * spacing * dir)) tips.push_back(p);
    }
  }
  return tips;
}

std::vector<int> select_frames(const std::string& spec, int count) {
  std::vector<int> out;
  auto bad = [&](const std::string& why) {
    return InputError(
        fmt::format("--frames '{}': {} (expected 'all', 'last', or indices and "
                    "ranges a-b separated by commas, of {} frames)",
                    spec, why, count));
  };
  if (spec == "all" || spec.empty()) {
    out.resize(static_cast<std::size_t>(count));
    std::iota(out.begin(), out.end(), 0);
    return out;
  }
  auto index = [&](const std::string& s) {
    std::size_t used = 0;
    int k = 0;
    try {
      k = std::stoi(s, &used);
    } catch (const std::exception&) {
      throw bad(fmt::format("'{}' is not an index", s));
    }
    if (used != s.size()) throw bad(fmt::format("'{}' is not an index", s));
    if (k < 0) k += count;
    if (k < 0 || k >= count) throw bad(fmt::format("frame {} does not exist", s));
    return k;
  };
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "last") {
      if (count == 0) throw bad("there is no frame");
      out.push_back(count - 1);
      continue;
    }
    const auto dash = item.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(index(item));
    } else {
      const int a = index(item.substr(0, dash)), b = index(item.substr(dash + 1));
      if (b < a) throw bad(fmt::format("range '{}' runs backwards", item));
      for (int k = a; k <= b; ++k) out.push_back(k);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty()) throw bad("no frame selected");
  return out;
}

CrackHistory analyze_output(const fs::path& out_dir, CrackOptions opt, const std::string& frames) {
  const auto index = read_pvd(out_dir);
  if (index.empty())
    throw InputError(fmt::format("{}: fields.pvd lists no frame", out_dir.string()));
  const auto chosen = select_frames(frames, static_cast<int>(index.size()));
  std::vector<double> positions, times;
  std::vector<std::vector<double>> damage;
  for (int k : chosen) {
    const Frame f = read_frame(index[k].file, {"damage"});
    if (positions.empty())
      positions = f.points;
    else if (f.points.size() != positions.size())
      throw InputError(
          fmt::format("{}: {} points, the first frame read has {}: frames of different "
                      "models",
                      f.file.string(), f.num_points, positions.size() / 3));
    damage.push_back(f.doubles("damage"));
    times.push_back(index[k].time);
  }
  // The initial damage is the first frame's, whichever frames are analysed.
  std::vector<double> initial;
  if (opt.exclude_initial && chosen.front() != 0) {
    const Frame f = read_frame(index[0].file, {"damage"});
    if (f.points.size() != positions.size())
      throw InputError(fmt::format("{}: {} points, frame {} has {}: frames of different models",
                                   f.file.string(), f.num_points, chosen.front(),
                                   positions.size() / 3));
    initial = f.doubles("damage");
  }
  const auto hints = read_deck_hints(out_dir / "log.txt");
  if (hints) {
    if (!(opt.spacing > 0)) opt.spacing = hints->spacing;
    if (!(opt.horizon > 0)) opt.horizon = hints->horizon;
  }
  std::vector<std::string> extra_origin;
  if (opt.seeds.empty() && hints && !hints->precracks.empty()) {
    const int w = opt.plane_normal >= 0 ? opt.plane_normal : auto_normal(positions);
    double h =
        opt.spacing > 0 ? opt.spacing : estimate_spacing(positions, w == 0 ? 1 : 0, w == 2 ? 1 : 2);
    opt.seeds = precrack_tips(positions, hints->precracks, w, h);
    extra_origin.assign(opt.seeds.size(), "deck");
  }
  CrackHistory h =
      analyze_cracks(positions, damage, times, opt, initial.empty() ? nullptr : &initial);
  for (std::size_t s = 0; s < extra_origin.size() && s < h.seed_origin.size(); ++s)
    h.seed_origin[s] = extra_origin[s];
  for (auto& fr : h.frames) fr.frame = chosen[static_cast<std::size_t>(fr.frame)];
  for (auto& e : h.events) e.frame = chosen[static_cast<std::size_t>(e.frame)];
  return h;
}

void write_crack_csv(const CrackHistory& h, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  auto p3 = [](Vec3 p) { return fmt::format("{:.9g},{:.9g},{:.9g}", p.x, p.y, p.z); };
  std::string paths = "frame,time,seed,branch,parent,point,x,y,z\n";
  std::string branches =
      "frame,time,seed,branch,parent,x0,y0,z0,x1,y1,z1,length,angle_deg,signed_angle_deg,"
      "chord_angle_deg,tip,initial_angle_deg,initial_signed_angle_deg\n";
  std::string segments =
      "frame,time,seed,branch,segment,x0,y0,z0,x1,y1,z1,length,angle_deg,signed_angle_deg\n";
  std::string tips = "frame,time,seed,track,x,y,z,length,speed\n";
  std::string events = "frame,time,seed,x,y,z\n";
  std::string seeds = "seed,origin,x,y,z\n";
  for (std::size_t q = 0; q < h.seeds.size(); ++q)
    seeds += fmt::format("{},{},{}\n", q, h.seed_origin[q], p3(h.seeds[q]));
  for (const auto& fr : h.frames) {
    for (const auto& b : fr.branches) {
      for (std::size_t q = 0; q < b.points.size(); ++q)
        paths += fmt::format("{},{:.9g},{},{},{},{},{}\n", fr.frame, fr.time, b.seed, b.id,
                             b.parent, q, p3(b.points[q]));
      branches += fmt::format(
          "{},{:.9g},{},{},{},{},{},{:.9g},{:.6f},{:.6f},{:.6f},{},{:.6f},{:.6f}\n", fr.frame,
          fr.time, b.seed, b.id, b.parent, p3(b.points.front()), p3(b.points.back()), b.length,
          b.angle_deg, b.signed_angle_deg, b.chord_angle_deg, b.tip ? 1 : 0, b.initial_angle_deg,
          b.initial_signed_angle_deg);
      for (std::size_t q = 0; q < b.segments.size(); ++q) {
        const auto& s = b.segments[q];
        segments += fmt::format("{},{:.9g},{},{},{},{},{},{:.9g},{:.6f},{:.6f}\n", fr.frame,
                                fr.time, b.seed, b.id, q, p3(s.a), p3(s.b), s.length, s.angle_deg,
                                s.signed_angle_deg);
      }
    }
    for (const auto& t : fr.tips)
      tips += fmt::format("{},{:.9g},{},{},{},{:.9g},{:.9g}\n", fr.frame, fr.time, t.seed, t.track,
                          p3(t.position), t.length, t.speed);
  }
  for (const auto& e : h.events)
    events += fmt::format("{},{:.9g},{},{}\n", e.frame, e.time, e.seed, p3(e.position));
  output::write_atomically(dir / "paths.csv", paths);
  output::write_atomically(dir / "branches.csv", branches);
  output::write_atomically(dir / "segments.csv", segments);
  output::write_atomically(dir / "tips.csv", tips);
  output::write_atomically(dir / "branching.csv", events);
  output::write_atomically(dir / "seeds.csv", seeds);
}

}  // namespace peridot::post
