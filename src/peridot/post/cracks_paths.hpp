#pragma once
// Skeleton and path extraction for the crack analysis (post/cracks.hpp), one frame at a time:
// the damaged band on the grid (holes filled, damage zones removed), its skeleton (thinning),
// shortest-path trees over it from the seeds (gaps bridged, unreached parts nucleating seeds of
// their own), pruned side branches, and the branches as simplified polylines with their angles,
// tips (extended to the band's end cap) and forks (moved to where the branches' lines meet).
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/post/cracks.hpp"
#include "peridot/post/cracks_grid.hpp"

namespace peridot::post::crack {

// The extraction of every frame of one analysis: the grid, the completed options, the cells left
// out (the first frame's damage), the seeds and their origins (nucleation appends to both), and
// the largest hole in the band that is filled (in cells).
struct Extractor {
  const Grid& g;
  CrackOptions opt;
  std::vector<std::uint8_t> excluded;
  std::vector<Vec3>* seeds;
  std::vector<std::string>* origin;
  double r_hole_cells = 0;

  // Clears the band's damage zones (CrackOptions::zone), which are wider than a crack.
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

  // The cracks of one frame: the band of its damage, the skeleton, the trees grown from the
  // seeds (nucleated ones appended to *seeds), their branches, tips and forks.
  FrameCracks run(const std::vector<double>& damage, double time, int frame);
};

}  // namespace peridot::post::crack
