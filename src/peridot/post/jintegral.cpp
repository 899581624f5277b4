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

// Sign of the turn a → b → c.
double orient(Vec3 a, Vec3 b, Vec3 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Whether the pair pq is cut by the crack trace ab, by the rule of the pre-crack cut
// (damage/precrack.cpp): p and q on different sides of the line ab, or one of them on it, and
// the crossing point within the trace, ends included.
bool crosses(Vec3 p, Vec3 q, Vec3 a, Vec3 b) {
  const double dp = orient(a, b, p), dq = orient(a, b, q);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const double t = dp / (dp - dq);
  const Vec3 hit = p + t * (q - p), ab = b - a;
  const double along = dot(hit - a, ab) / dot(ab, ab);
  return along >= 0 && along <= 1;
}

}  // namespace

JResult jintegral(const JFields& f, const JMaterial& mat, const JOptions& opt) {
  const std::size_t n = f.volume.size();
  if (f.positions.size() != 3 * n || f.displacement.size() != 3 * n)
    throw InputError("J-integral: positions, displacements and volumes of different sizes");
  const double r_out = opt.radius, r_in = opt.inner > 0 ? opt.inner : 0.5 * opt.radius;
  const double rho = opt.gradient_radius;
  if (!(r_out > 0) || !(r_in < r_out))
    throw InputError(fmt::format("J-integral: the annulus {} < r < {} m is empty", r_in, r_out));
  if (!(rho > 0)) throw InputError("J-integral: the gradient radius must be positive");
  const double s_open = opt.open_stretch > 0 ? opt.open_stretch : INFINITY;
  const double len = std::hypot(opt.direction.x, opt.direction.y);
  if (!(len > 0)) throw InputError("J-integral: the crack direction has no in-plane component");
  const Vec3 e1{opt.direction.x / len, opt.direction.y / len, 0}, e2{-e1.y, e1.x, 0};

  // The nodes that the annulus' gradients can reach, binned by cells of the gradient radius.
  auto pos = [&](std::size_t i) { return Vec3{f.positions[3 * i], f.positions[3 * i + 1], 0}; };
  auto disp = [&](std::size_t i) {
    return Vec3{f.displacement[3 * i], f.displacement[3 * i + 1], 0};
  };
  const Vec3 tip{opt.tip.x, opt.tip.y, 0};
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n; ++i)
    if (norm(pos(i) - tip) <= r_out + rho) near.push_back(i);
  const auto cell_of = [&](Vec3 p) {
    return std::pair<long, long>{static_cast<long>(std::floor((p.x - tip.x) / rho)),
                                 static_cast<long>(std::floor((p.y - tip.y) / rho))};
  };
  const auto key = [](std::pair<long, long> c) { return c.first * 1000003L + c.second; };
  std::unordered_map<long, std::vector<std::size_t>> cells;
  for (std::size_t i : near) cells[key(cell_of(pos(i)))].push_back(i);

  // Hooke's law in the plane: σ = λ' tr ε I + 2μ ε, λ' = λ (plane strain) or the plane-stress
  // 2μλ/(λ + 2μ).
  const double E = mat.youngs, nu = mat.poisson, mu = E / (2 * (1 + nu));
  const double lambda =
      mat.plane_strain ? E * nu / ((1 + nu) * (1 - 2 * nu)) : E * nu / (1 - nu * nu);

  JResult out;
  out.inner = r_in;
  out.outer = r_out;
  out.material = mat;
  out.e_prime = mat.plane_strain ? E / (1 - nu * nu) : E;
  double J = 0;
  for (std::size_t i : near) {
    const Vec3 xi = pos(i), d = xi - tip;
    const double r = norm(d);
    if (r <= r_in || r >= r_out) continue;
    ++out.nodes;
    // The gradient: H K⁻¹ with K = Σ ξ⊗ξ V, H = Σ (u_j − u_i)⊗ξ V (global axes).
    double k00 = 0, k01 = 0, k11 = 0, h00 = 0, h01 = 0, h10 = 0, h11 = 0;
    const Vec3 ui = disp(i);
    const auto [cx, cy] = cell_of(xi);
    for (long a = cx - 1; a <= cx + 1; ++a)
      for (long b = cy - 1; b <= cy + 1; ++b) {
        const auto it = cells.find(key({a, b}));
        if (it == cells.end()) continue;
        for (std::size_t j : it->second) {
          if (j == i) continue;
          const Vec3 xj = pos(j), xi_ij = xj - xi;
          const double l = norm(xi_ij);
          if (l > rho) continue;
          const Vec3 eta = disp(j) - ui;
          if (norm(xi_ij + eta) / l - 1 > s_open) {
            ++out.cut_pairs;
            continue;
          }
          bool cut = false;
          for (const auto& c : f.cracks) cut = cut || crosses(xi, xj, c[0], c[1]);
          if (cut) {
            ++out.cut_pairs;
            continue;
          }
          const double V = f.volume[j];
          k00 += xi_ij.x * xi_ij.x * V, k01 += xi_ij.x * xi_ij.y * V, k11 += xi_ij.y * xi_ij.y * V;
          h00 += eta.x * xi_ij.x * V, h01 += eta.x * xi_ij.y * V;
          h10 += eta.y * xi_ij.x * V, h11 += eta.y * xi_ij.y * V;
        }
      }
    const double det = k00 * k11 - k01 * k01, tr = k00 + k11;
    if (!(det > 1e-6 * tr * tr)) {  // a line of neighbours or none: no 2D gradient
      ++out.singular;
      continue;
    }
    const double i00 = k11 / det, i01 = -k01 / det, i11 = k00 / det;
    // ∇u in global axes (G_ab = ∂u_a/∂x_b), then in crack axes: R G Rᵀ, rows of R = e1, e2.
    const double g[2][2] = {{h00 * i00 + h01 * i01, h00 * i01 + h01 * i11},
                            {h10 * i00 + h11 * i01, h10 * i01 + h11 * i11}};
    const double R[2][2] = {{e1.x, e1.y}, {e2.x, e2.y}};
    double gl[2][2] = {};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c)
          for (int e = 0; e < 2; ++e) gl[a][b] += R[a][c] * g[c][e] * R[b][e];
    const double e11 = gl[0][0], e22 = gl[1][1], e12 = 0.5 * (gl[0][1] + gl[1][0]);
    const double s11 = lambda * (e11 + e22) + 2 * mu * e11,
                 s22 = lambda * (e11 + e22) + 2 * mu * e22, s12 = 2 * mu * e12;
    const double W = 0.5 * (s11 * e11 + s22 * e22 + 2 * s12 * e12);
    // q,j = q'(r) x_j / r in crack axes; linear q' = −1/(r_out − r_in), smooth
    // q' = −6 t (1 − t)/(r_out − r_in) with t = (r − r_in)/(r_out − r_in).
    const double t = (r - r_in) / (r_out - r_in);
    const double dq = (opt.smooth_q ? -6 * t * (1 - t) : -1.0) / (r_out - r_in);
    const double x1 = dot(d, e1), x2 = dot(d, e2), s = dq / r;
    const double q1 = s * x1, q2 = s * x2;
    const double u11 = gl[0][0], u21 = gl[1][0];  // u_k,1
    const double integrand = (s11 * u11 + s12 * u21 - W) * q1 + (s12 * u11 + s22 * u21) * q2;
    J += integrand * f.volume[i] / mat.thickness;
  }
  if (out.nodes == 0)
    throw InputError(fmt::format(
        "J-integral: no node in the annulus {:.4g} < r < {:.4g} m about the tip ({:.6g}, {:.6g})",
        r_in, r_out, tip.x, tip.y));
  out.j = J;
  out.k = J > 0 ? std::sqrt(J * out.e_prime) : 0;
  return out;
}

namespace {

// What J needs from the run's deck: log.txt's resolved deck (every default filled in).
struct DeckFacts {
  int dimension = 3;
  bool plane_strain = false;
  double thickness = 1;
  struct Block {
    std::string material;
    double horizon = 0;
  };
  std::vector<Block> blocks;
  struct Material {
    std::string model;
    std::optional<double> K, G, E, nu, critical_stretch, fracture_energy;
  };
  std::map<std::string, Material> materials;
  std::vector<std::array<Vec3, 2>> cracks;
};

DeckFacts read_deck(const fs::path& log_txt) {
  std::ifstream in(log_txt);
  if (!in)
    throw InputError(
        fmt::format("'{}' does not exist: expected the log of `peridot run`", log_txt.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str(), marker = "# resolved deck";
  const auto at = text.find(marker);
  if (at == std::string::npos)
    throw InputError(
        fmt::format("{}: no '{}' section: the J-integral needs the deck's "
                    "material, horizon and pre-cracks",
                    log_txt.string(), marker));
  DeckFacts d;
  try {
    const YAML::Node deck = YAML::Load(text.substr(at));
    const YAML::Node disc = deck["discretization"];
    if (disc && disc["dimension"]) d.dimension = disc["dimension"].as<int>();
    if (disc && disc["plane"]) d.plane_strain = disc["plane"].as<std::string>() == "strain";
    if (disc && disc["thickness"]) d.thickness = disc["thickness"].as<double>();
    for (const auto& b : deck["blocks"]) {
      DeckFacts::Block blk;
      if (b["material"]) blk.material = b["material"].as<std::string>();
      if (b["horizon"]) blk.horizon = b["horizon"].as<double>();
      d.blocks.push_back(blk);
    }
    auto opt = [](const YAML::Node& n, const char* key) {
      return n && n[key] ? std::optional<double>(n[key].as<double>()) : std::nullopt;
    };
    for (const auto& m : deck["materials"]) {
      DeckFacts::Material mat;
      const YAML::Node v = m.second;
      if (v["model"]) mat.model = v["model"].as<std::string>();
      mat.K = opt(v, "bulk_modulus"), mat.G = opt(v, "shear_modulus");
      mat.E = opt(v, "youngs_modulus"), mat.nu = opt(v, "poissons_ratio");
      mat.critical_stretch = opt(v["failure"], "critical_stretch");
      mat.fracture_energy = opt(v["failure"], "fracture_energy");
      d.materials[m.first.as<std::string>()] = mat;
    }
    auto vec = [](const YAML::Node& p) { return Vec3{p[0].as<double>(), p[1].as<double>(), 0}; };
    for (const auto& p : deck["precracks"]) {
      if (p["segment"]) {
        d.cracks.push_back({vec(p["segment"]["start"]), vec(p["segment"]["end"])});
      } else if (p["rectangle"]) {
        // The trace in the plane: the two farthest of the projected corners.
        const Vec3 c = vec(p["rectangle"]["corner"]), a = vec(p["rectangle"]["edge1"]),
                   b = vec(p["rectangle"]["edge2"]);
        const std::array<Vec3, 4> q = {c, c + a, c + b, c + a + b};
        std::array<Vec3, 2> best{q[0], q[1]};
        for (std::size_t i = 0; i < 4; ++i)
          for (std::size_t j = i + 1; j < 4; ++j)
            if (norm(q[i] - q[j]) > norm(best[0] - best[1])) best = {q[i], q[j]};
        d.cracks.push_back(best);
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}: the resolved deck after '{}' is not readable: {}",
                                 log_txt.string(), marker, e.what()));
  }
  return d;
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
  const DeckFacts deck = read_deck(out_dir / "log.txt");
  if (deck.dimension != 2)
    throw InputError(
        fmt::format("{}: a {}D run; `post jintegral` supports 2D runs only "
                    "(plane stress and plane strain)",
                    out_dir.string(), deck.dimension));
  const Frame fr =
      read_frame(index[static_cast<std::size_t>(k)].file, {"displacement", "volume", "block"});
  JFields f;
  f.positions = fr.points;
  f.displacement = fr.doubles("displacement");
  f.volume = fr.doubles("volume");
  f.cracks = deck.cracks;
  const auto block = fr.integers("block");

  // The tip must lie in the body: within a spacing of a node (spacing from its volume).
  std::size_t nearest = 0;
  double dist = INFINITY;
  for (std::size_t i = 0; i < f.volume.size(); ++i) {
    const double dd =
        std::hypot(f.positions[3 * i] - opt.tip.x, f.positions[3 * i + 1] - opt.tip.y);
    if (dd < dist) dist = dd, nearest = i;
  }
  const double spacing = f.volume.empty() ? 0 : std::sqrt(f.volume[nearest] / deck.thickness);
  if (f.volume.empty() || dist > spacing)
    throw InputError(fmt::format(
        "--tip {:.6g},{:.6g}: outside the body (the nearest node is {:.4g} m away, the spacing "
        "there {:.4g} m)",
        opt.tip.x, opt.tip.y, dist, spacing));
  const auto b = static_cast<std::size_t>(block[nearest]);
  if (b >= deck.blocks.size())
    throw InputError(fmt::format("{}: node {} is of block {}, the deck has {} blocks",
                                 fr.file.string(), nearest, b, deck.blocks.size()));
  const DeckFacts::Block& blk = deck.blocks[b];
  const auto mit = deck.materials.find(blk.material);
  if (mit == deck.materials.end())
    throw InputError(fmt::format("{}: the deck has no material '{}' (block {})", out_dir.string(),
                                 blk.material, b));
  const DeckFacts::Material& m = mit->second;

  JMaterial mat;
  mat.thickness = deck.thickness;
  mat.plane_strain = opt.plane_strain.value_or(deck.plane_strain);
  if (opt.youngs && opt.poisson) {
    mat.youngs = *opt.youngs, mat.poisson = *opt.poisson;
  } else {
    const auto [E, nu] = youngs_and_poisson(m.model, m.K, m.G, m.E, m.nu, mat.plane_strain);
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
    // The critical stretch; from a fracture energy by the bond-based relation of the plane
    // bulk modulus κ (material/elastic.cpp, constant influence): s0 = √(π G0 / (3 κ δ)).
    if (m.critical_stretch) {
      o.open_stretch = *m.critical_stretch;
    } else if (m.fracture_energy && delta > 0) {
      const double E = mat.youngs, nu = mat.poisson;
      const double kappa =
          mat.plane_strain ? E / (2 * (1 + nu) * (1 - 2 * nu)) : E / (2 * (1 - nu));
      o.open_stretch = std::sqrt(std::numbers::pi * *m.fracture_energy / (3 * kappa * delta));
    }
  }
  JResult res = jintegral(f, mat, o);
  res.time = index[static_cast<std::size_t>(k)].time;
  res.frame = k;
  res.horizon = delta;
  return res;
}

}  // namespace peridot::post
