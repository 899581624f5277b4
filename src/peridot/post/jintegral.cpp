// The J-integral around a crack tip (post/jintegral.hpp): the domain integral on the
// correspondence gradient of the displacements, and what a run folder gives it.
#include "peridot/post/jintegral.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "peridot/core/error.hpp"
#include "peridot/post/frames.hpp"
#include "peridot/post/run_record.hpp"

namespace peridot::post {

namespace fs = std::filesystem;

std::array<double, 2> youngs_and_poisson(const std::string& model, std::optional<double> K,
                                         std::optional<double> G, std::optional<double> E,
                                         std::optional<double> nu, bool plane_strain) {
  if (model == "pmb") {
    // Bond-based: ν is fixed (material/pmb.cpp), the modulus is E or K.
    const double v = plane_strain ? 0.25 : 1.0 / 3.0;
    if (E) return {*E, v};
    if (K) return {3 * *K * (1 - 2 * v), v};
    throw InputError("material of model 'pmb' has neither youngs_modulus nor bulk_modulus");
  }
  const int given = (K ? 1 : 0) + (G ? 1 : 0) + (E ? 1 : 0) + (nu ? 1 : 0);
  if (given != 2)
    throw InputError(fmt::format(
        "material of model '{}' gives {} of bulk_modulus, shear_modulus, youngs_modulus and "
        "poissons_ratio, expected two (or give --youngs and --poisson)",
        model, given));
  if (E && nu) return {*E, *nu};
  if (K && G) return {9 * *K * *G / (3 * *K + *G), (3 * *K - 2 * *G) / (2 * (3 * *K + *G))};
  if (E && G) return {*E, *E / (2 * *G) - 1};
  if (K && E) return {*E, (3 * *K - *E) / (6 * *K)};
  if (K && nu) return {3 * *K * (1 - 2 * *nu), *nu};
  return {2 * *G * (1 + *nu), *nu};  // G and ν
}

namespace {

// Whether the pair pq is cut by the crack parallelogram c = (corner, edge1, edge2), by the rule
// of the pre-crack cut (damage/precrack.cpp): p and q on different sides of its plane, or one
// of them on it, and the crossing point within the parallelogram, edges included.
bool crosses(const std::array<Vec3, 3>& c, Vec3 p, Vec3 q) {
  const Vec3 n = cross(c[1], c[2]);
  const double dp = dot(p - c[0], n), dq = dot(q - c[0], n);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const Vec3 hit = p + (dp / (dp - dq)) * (q - p) - c[0];
  const double e11 = dot(c[1], c[1]), e12 = dot(c[1], c[2]), e22 = dot(c[2], c[2]);
  const double h1 = dot(hit, c[1]), h2 = dot(hit, c[2]), det = e11 * e22 - e12 * e12;
  const double a = (h1 * e22 - h2 * e12) / det, b = (h2 * e11 - h1 * e12) / det;
  return a >= 0 && a <= 1 && b >= 0 && b <= 1;
}

// The inverse of a symmetric 3x3 K; false when it is (near) singular in its first `dim` axes
// (det ≤ 1e-6 tr^dim: neighbours on a line, or on a plane in 3D).
bool invert(double k[3][3], int dim, double inv[3][3]) {
  if (dim == 2) k[2][2] = 0.5 * (k[0][0] + k[1][1]), k[0][2] = k[1][2] = k[2][0] = k[2][1] = 0;
  const double c00 = k[1][1] * k[2][2] - k[1][2] * k[2][1];
  const double c01 = k[1][2] * k[2][0] - k[1][0] * k[2][2];
  const double c02 = k[1][0] * k[2][1] - k[1][1] * k[2][0];
  const double det = k[0][0] * c00 + k[0][1] * c01 + k[0][2] * c02;
  double tr = 0;
  for (int a = 0; a < dim; ++a) tr += k[a][a];
  const double det_d = dim == 2 ? det / k[2][2] : det;
  if (!(det_d > 1e-6 * std::pow(tr, dim))) return false;
  inv[0][0] = c00 / det, inv[1][0] = c01 / det, inv[2][0] = c02 / det;
  inv[0][1] = (k[0][2] * k[2][1] - k[0][1] * k[2][2]) / det;
  inv[1][1] = (k[0][0] * k[2][2] - k[0][2] * k[2][0]) / det;
  inv[2][1] = (k[0][1] * k[2][0] - k[0][0] * k[2][1]) / det;
  inv[0][2] = (k[0][1] * k[1][2] - k[0][2] * k[1][1]) / det;
  inv[1][2] = (k[0][2] * k[1][0] - k[0][0] * k[1][2]) / det;
  inv[2][2] = (k[0][0] * k[1][1] - k[0][1] * k[1][0]) / det;
  return true;
}

}  // namespace

std::array<Vec3, 3> JFields::segment(Vec3 a, Vec3 b) {
  return {Vec3{a.x, a.y, -1}, Vec3{b.x - a.x, b.y - a.y, 0}, Vec3{0, 0, 2}};
}

JResult jintegral(const JFields& f, const JMaterial& mat, const JOptions& opt) {
  const std::size_t n = f.volume.size();
  const int dim = f.dimension;
  if (f.positions.size() != 3 * n || f.displacement.size() != 3 * n)
    throw InputError("J-integral: positions, displacements and volumes of different sizes");
  if (dim != 2 && dim != 3) throw InputError("J-integral: the dimension must be 2 or 3");
  const double r_out = opt.radius, r_in = opt.inner > 0 ? opt.inner : 0.5 * opt.radius;
  const double rho = opt.gradient_radius;
  if (!(r_out > 0) || !(r_in < r_out))
    throw InputError(fmt::format("J-integral: the annulus {} < r < {} m is empty", r_in, r_out));
  if (!(rho > 0)) throw InputError("J-integral: the gradient radius must be positive");
  const double s_open = opt.open_stretch > 0 ? opt.open_stretch : INFINITY;
  const double len = std::hypot(opt.direction.x, opt.direction.y);
  if (!(len > 0)) throw InputError("J-integral: the crack direction has no in-plane component");
  // Crack axes: rows of R, e1 along the crack, e2 = e3 × e1, e3 = z (the crack front in 3D).
  const double R[3][3] = {{opt.direction.x / len, opt.direction.y / len, 0},
                          {-opt.direction.y / len, opt.direction.x / len, 0},
                          {0, 0, 1}};

  // The nodes that the annulus' gradients can reach (r is the distance from the tip in the
  // plane; in 3D from the front, the line through the tip along z), binned by the gradient radius.
  auto pos = [&](std::size_t i) {
    return Vec3{f.positions[3 * i], f.positions[3 * i + 1], f.positions[3 * i + 2]};
  };
  auto disp = [&](std::size_t i) {
    return Vec3{f.displacement[3 * i], f.displacement[3 * i + 1], f.displacement[3 * i + 2]};
  };
  auto planar = [&](std::size_t i) {
    return Vec3{f.positions[3 * i] - opt.tip.x, f.positions[3 * i + 1] - opt.tip.y, 0};
  };
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n; ++i)
    if (norm(planar(i)) <= r_out + rho) near.push_back(i);
  using Cell = std::array<long, 3>;
  const auto cell_of = [&](Vec3 p) {
    return Cell{static_cast<long>(std::floor((p.x - opt.tip.x) / rho)),
                static_cast<long>(std::floor((p.y - opt.tip.y) / rho)),
                static_cast<long>(std::floor(p.z / rho))};
  };
  const auto key = [](Cell c) { return (c[0] * 1000003L + c[1]) * 1000003L + c[2]; };
  std::unordered_map<long, std::vector<std::size_t>> cells;
  for (std::size_t i : near) cells[key(cell_of(pos(i)))].push_back(i);

  // Hooke's law: σ = λ' tr ε I + 2μ ε, λ' = λ in 3D and plane strain, the plane-stress
  // 2μλ/(λ + 2μ) = Eν/(1 − ν²) in plane stress (in 2D, ε_k3 = 0).
  const double E = mat.youngs, nu = mat.poisson, mu = E / (2 * (1 + nu));
  const double lambda =
      mat.plane_strain || dim == 3 ? E * nu / ((1 + nu) * (1 - 2 * nu)) : E * nu / (1 - nu * nu);

  JResult out;
  out.inner = r_in;
  out.outer = r_out;
  out.material = mat;
  out.e_prime = mat.plane_strain ? E / (1 - nu * nu) : E;
  double J = 0;
  for (std::size_t i : near) {
    const Vec3 xi = pos(i), d = planar(i);
    const double r = norm(d);
    if (r <= r_in || r >= r_out) continue;
    ++out.nodes;
    // The gradient: H K⁻¹ with K = Σ ξ⊗ξ V, H = Σ (u_j − u_i)⊗ξ V (global axes).
    double k[3][3] = {}, h[3][3] = {};
    const Vec3 ui = disp(i);
    const Cell c = cell_of(xi);
    for (long a = c[0] - 1; a <= c[0] + 1; ++a)
      for (long b = c[1] - 1; b <= c[1] + 1; ++b)
        for (long z = c[2] - 1; z <= c[2] + 1; ++z) {
          const auto it = cells.find(key({a, b, z}));
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) {
            if (j == i) continue;
            const Vec3 xj = pos(j), xi_ij = xj - xi;
            const double l = norm(xi_ij);
            if (l > rho) continue;
            const Vec3 eta = disp(j) - ui;
            bool cut = norm(xi_ij + eta) / l - 1 > s_open;
            for (const auto& cr : f.cracks) cut = cut || crosses(cr, xi, xj);
            if (cut) {
              ++out.cut_pairs;
              continue;
            }
            const double V = f.volume[j];
            for (int p = 0; p < 3; ++p)
              for (int q = 0; q < 3; ++q) {
                k[p][q] += xi_ij[p] * xi_ij[q] * V;
                h[p][q] += eta[p] * xi_ij[q] * V;
              }
          }
        }
    double inv[3][3];
    if (!invert(k, dim, inv)) {
      ++out.singular;
      continue;
    }
    // ∇u in global axes (G_ab = ∂u_a/∂x_b), then in crack axes: R G Rᵀ.
    double g[3][3] = {}, gl[3][3] = {};
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b)
        for (int e = 0; e < dim; ++e) g[a][b] += h[a][e] * inv[e][b];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) gl[a][b] += R[a][p] * g[p][q] * R[b][q];
    double eps[3][3], sig[3][3], W = 0;
    const double tr = gl[0][0] + gl[1][1] + gl[2][2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) eps[a][b] = 0.5 * (gl[a][b] + gl[b][a]);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        sig[a][b] = 2 * mu * eps[a][b] + (a == b ? lambda * tr : 0);
        W += 0.5 * sig[a][b] * eps[a][b];
      }
    // q,j = q'(r) x_j / r in crack axes (q,3 = 0); linear q' = −1/(r_out − r_in), smooth
    // q' = −6 t (1 − t)/(r_out − r_in) with t = (r − r_in)/(r_out − r_in).
    const double t = (r - r_in) / (r_out - r_in);
    const double dq = (opt.smooth_q ? -6 * t * (1 - t) : -1.0) / (r_out - r_in);
    const double qj[2] = {dq / r * (R[0][0] * d.x + R[0][1] * d.y),
                          dq / r * (R[1][0] * d.x + R[1][1] * d.y)};
    double integrand = 0;
    for (int j = 0; j < 2; ++j) {
      double term = j == 0 ? -W : 0;
      for (int kk = 0; kk < 3; ++kk) term += sig[kk][j] * gl[kk][0];  // σ_kj u_k,1
      integrand += term * qj[j];
    }
    J += integrand * f.volume[i] / mat.thickness;
  }
  if (out.nodes == 0)
    throw InputError(fmt::format(
        "J-integral: no node in the annulus {:.4g} < r < {:.4g} m about the tip ({:.6g}, {:.6g})",
        r_in, r_out, opt.tip.x, opt.tip.y));
  out.j = J;
  out.k = J > 0 ? std::sqrt(J * out.e_prime) : 0;
  return out;
}

namespace {

// What the J-integral needs of the model: run.json's record (post/run_record.hpp), with its
// materials.
RunRecord read_model(const fs::path& out_dir) {
  RunRecord r = read_run_record(out_dir);
  if (!r.has_materials)
    throw InputError(
        fmt::format("'{}' has no key 'materials' (the J-integral needs the "
                    "materials' elastic constants): run its deck again",
                    r.file.string()));
  return r;
}

}  // namespace

JResult jintegral_of_run(const fs::path& out_dir, const JOptions& opt) {
  const auto index = read_pvd(out_dir);
  if (index.empty())
    throw InputError(fmt::format("{}: fields.pvd lists no frame", out_dir.string()));
  const int count = static_cast<int>(index.size());
  const int k = opt.frame < 0 ? count + opt.frame : opt.frame;
  if (k < 0 || k >= count)
    throw InputError(
        fmt::format("--frame {}: the run has {} frames (0 to {})", opt.frame, count, count - 1));
  const RunRecord deck = read_model(out_dir);
  if (deck.dimension != 2 && deck.dimension != 3)
    throw InputError(fmt::format("{}: dimension {} in the deck: expected 2 or 3", out_dir.string(),
                                 deck.dimension));
  const bool three_d = deck.dimension == 3;
  const Frame fr =
      read_frame(index[static_cast<std::size_t>(k)].file, {"displacement", "volume", "block"});
  JFields f;
  f.positions = fr.points;
  f.displacement = fr.doubles("displacement");
  f.volume = fr.doubles("volume");
  f.cracks = deck.precracks;
  f.dimension = deck.dimension;
  const auto block = fr.integers("block");

  // The tip must lie in the body: within a spacing of a node (spacing from its volume).
  std::size_t nearest = 0;
  double dist = INFINITY;
  for (std::size_t i = 0; i < f.volume.size(); ++i) {
    const double dd =
        std::hypot(f.positions[3 * i] - opt.tip.x, f.positions[3 * i + 1] - opt.tip.y);
    if (dd < dist) dist = dd, nearest = i;
  }
  const double spacing = f.volume.empty() ? 0
                         : three_d        ? std::cbrt(f.volume[nearest])
                                          : std::sqrt(f.volume[nearest] / deck.thickness);
  if (f.volume.empty() || dist > spacing)
    throw InputError(fmt::format(
        "--tip {:.6g},{:.6g}: outside the body (the nearest node is {:.4g} m away, the spacing "
        "there {:.4g} m)",
        opt.tip.x, opt.tip.y, dist, spacing));
  const auto b = static_cast<std::size_t>(block[nearest]);
  if (b >= deck.blocks.size())
    throw InputError(fmt::format("{}: node {} is of block {}, the deck has {} blocks",
                                 fr.file.string(), nearest, b, deck.blocks.size()));
  const RunBlock& blk = deck.blocks[b];
  const auto mit = std::find_if(deck.materials.begin(), deck.materials.end(),
                                [&](const RunMaterial& rm) { return rm.name == blk.material; });
  if (mit == deck.materials.end())
    throw InputError(fmt::format("{}: the deck has no material '{}' (block {})", out_dir.string(),
                                 blk.material, b));
  const RunMaterial& m = *mit;

  JMaterial mat;
  mat.thickness = deck.thickness;
  if (three_d) {
    // The plate's thickness along z: its nodes' extent plus a spacing; J is its average.
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < f.volume.size(); ++i)
      lo = std::min(lo, f.positions[3 * i + 2]), hi = std::max(hi, f.positions[3 * i + 2]);
    mat.thickness = hi - lo + spacing;
  }
  mat.plane_strain = opt.plane_strain.value_or(three_d || deck.plane_strain);
  if (opt.youngs && opt.poisson) {
    mat.youngs = *opt.youngs, mat.poisson = *opt.poisson;
  } else {
    // The material's constants are the model's, in the run's plane (PMB's fixed nu is 1/3 in
    // plane stress, 1/4 in plane strain); --plane chooses only E' below.
    const auto [E, nu] =
        youngs_and_poisson(m.model, m.bulk_modulus, m.shear_modulus, m.youngs_modulus,
                           m.poissons_ratio, three_d || deck.plane_strain);
    mat.youngs = opt.youngs.value_or(E), mat.poisson = opt.poisson.value_or(nu);
  }

  JOptions o = opt;
  const double delta = blk.horizon;
  const double r_in = o.inner > 0 ? o.inner : 0.5 * o.radius;
  if (!(o.radius > 0))
    throw InputError(fmt::format("--radius {}: expected a positive radius in m", o.radius));
  if (!(r_in < o.radius))
    throw InputError(
        fmt::format("--inner {:.4g}: must be less than --radius {:.4g}", r_in, o.radius));
  if (r_in < o.min_inner_horizons * delta * (1 - 1e-9))
    throw InputError(fmt::format(
        "--radius {:.4g}: the annulus' inner radius {:.4g} m is less than {:g} horizons "
        "({:.4g} m); J from fields that near the tip is not the continuum's: give --radius >= "
        "{:.4g} (or --inner >= {:.4g})",
        o.radius, r_in, o.min_inner_horizons, o.min_inner_horizons * delta,
        2 * o.min_inner_horizons * delta, o.min_inner_horizons * delta));
  if (!(o.gradient_radius > 0)) o.gradient_radius = delta > 0 ? delta : 3 * spacing;
  if (!(o.open_stretch > 0)) {
    // The critical stretch; from a fracture energy by the bond-based relation of the (plane)
    // bulk modulus κ (material/elastic.cpp, constant influence): s0 = √(π G0 / (3 κ δ)) in 2D,
    // √(5 G0 / (9 K δ)) in 3D.
    if (m.critical_stretch) {
      o.open_stretch = *m.critical_stretch;
    } else if (m.fracture_energy && delta > 0) {
      const double E = mat.youngs, nu = mat.poisson, G0 = *m.fracture_energy;
      if (three_d) {
        o.open_stretch = std::sqrt(5 * G0 / (9 * E / (3 * (1 - 2 * nu)) * delta));
      } else {
        const double kappa =
            mat.plane_strain ? E / (2 * (1 + nu) * (1 - 2 * nu)) : E / (2 * (1 - nu));
        o.open_stretch = std::sqrt(std::numbers::pi * G0 / (3 * kappa * delta));
      }
    }
  }
  JResult res = jintegral(f, mat, o);
  res.time = index[static_cast<std::size_t>(k)].time;
  res.frame = k;
  res.horizon = delta;
  return res;
}

}  // namespace peridot::post
