#pragma once
// The crack analysis's grid (post/cracks.hpp): the analysis plane, the square grid of the
// lattice spacing on it, and the operations on images over that grid (cell means, hole filling,
// thinning, chamfer distances, damage zones) and on polylines in the plane (angles, fitted
// directions, simplification). Shared by the path extraction and the reading of an output folder.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot::post::crack {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The analysis plane: axes u, v and the normal w (indices 0..2), and the grid on it.
struct Grid {
  int u = 0, v = 1, w = 2;
  double h = 1;
  double u0 = 0, v0 = 0, wmid = 0;  // cell (1, 1) is centred at (u0, v0); cells 0 and n-1 pad
  int nx = 0, ny = 0;
  std::vector<int> cell_of;  // per node
  std::vector<int> count;    // nodes per cell
  // The body: cells with a node, and empty cells mostly surrounded by such (jittered lattices).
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

// The axis normal to the analysis plane when none is given: z for a model with no extent in
// z (2D), else the axis of its smallest extent (a plate's thickness).
int auto_normal(const std::vector<double>& x);

// Median distance from a node to its nearest distinct neighbour in the plane (a hash grid).
double estimate_spacing(const std::vector<double>& x, int u, int v);

// The grid of cells of size h on the plane normal to axis w over the positions x (3 per node),
// with a padding cell all round, and its body (see Grid::body).
Grid make_grid(const std::vector<double>& x, int w, double h);

// Cell means of a node field; empty body cells take the mean of their non-empty neighbours.
std::vector<double> cell_mean(const Grid& g, const std::vector<double>& f);

// Fills the 4-connected components of background not connected to the grid's border whose
// size is at most max_cells.
void fill_holes(const Grid& g, std::vector<std::uint8_t>& d, std::size_t max_cells);

// Zhang-Suen thinning (the border cells are background).
void thin(const Grid& g, std::vector<std::uint8_t>& img);

// Chamfer distance (in cells) to the nearest cell where src is set.
std::vector<double> distance_to(const Grid& g, const std::vector<std::uint8_t>& src);

// Chamfer distance (in cells) to the nearest background cell.
std::vector<double> distance_to_background(const Grid& g, const std::vector<std::uint8_t>& d);

// Damage zones: the parts of the band that hold a disc of radius r (in cells), i.e. the
// morphological opening of the band by that disc. They are wider than a crack.
std::vector<std::uint8_t> damage_zones(const Grid& g, const std::vector<std::uint8_t>& d, double r);

// Angles of a direction t in the plane against the reference direction d (both in the plane).
void angles(const Grid& g, Vec3 t, Vec3 d, double& unsigned_deg, double& signed_deg);

// Unit direction of the least-squares line through pts[a..b], oriented from pts[a] to pts[b].
Vec3 fit_direction(const Grid& g, const std::vector<Vec3>& pts, std::size_t a, std::size_t b);

// Douglas-Peucker: indices of the kept vertices.
void simplify(const std::vector<Vec3>& p, std::size_t a, std::size_t b, double tol,
              std::vector<std::size_t>& keep);

}  // namespace peridot::post::crack
