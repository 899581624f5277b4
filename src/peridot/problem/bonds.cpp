// The bonds' setup once the families exist: bonds dropped between blocks, bond weights
// (influence function, partial volumes, surface correction), weighted volumes.
#include "peridot/problem/bonds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace peridot {

namespace {

// Fraction of a neighbour's cell inside the horizon, the cell taken as a sphere (disk in 2D)
// of the same volume (area) centred at the neighbour, at distance r: the lens volume of two
// spheres (area of two disks) over the cell's. Symmetric in the two ends. At delta/dx = 3.5 and
// 6.5 the bulk weighted volume errs by +4.4% and +1.1% (exact cube overlap: +3.3%, +1.0%).
double overlap_fraction(double r, double delta, double spacing, int dimension) {
  const double rc = cell_radius(spacing, dimension), R = delta;
  if (r >= R + rc) return 0.0;
  if (r <= R - rc) return 1.0;
  if (dimension == 3) {
    const double lens = std::numbers::pi * (R + rc - r) * (R + rc - r) *
                        (r * r + 2 * r * rc - 3 * rc * rc + 2 * r * R + 6 * rc * R - 3 * R * R) /
                        (12 * r);
    return lens / (4.0 / 3.0 * std::numbers::pi * rc * rc * rc);
  }
  const double a = (r * r + rc * rc - R * R) / (2 * r * rc),
               b = (r * r + R * R - rc * rc) / (2 * r * R);
  const double area =
      rc * rc * std::acos(std::clamp(a, -1.0, 1.0)) + R * R * std::acos(std::clamp(b, -1.0, 1.0)) -
      0.5 * std::sqrt(std::max(0.0, (-r + rc + R) * (r + rc - R) * (r - rc + R) * (r + rc + R)));
  return area / (std::numbers::pi * rc * rc);
}

// Reference bond j - i and its squared length.
inline double reference_bond(const Model& m, std::size_t i, std::size_t j, double xi[3]) {
  double r2 = 0;
  for (int e = 0; e < 3; ++e) {
    xi[e] = m.x[3 * j + e] - m.x[3 * i + e];
    r2 += xi[e] * xi[e];
  }
  return r2;
}

}  // namespace

// Radius of the sphere (3D) or disk (2D) of a lattice cell's volume (area): the cell as the
// overlap calculation sees it.
double cell_radius(double spacing, int dimension) {
  return dimension == 3 ? spacing * std::cbrt(3.0 / (4.0 * std::numbers::pi))
                        : spacing / std::sqrt(std::numbers::pi);
}

// Influence function x partial-volume fraction per bond; left empty when every factor is 1.
// Both ends of a bond compute the same factor from the same numbers.
void compute_bond_scales(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                         const config::Discretization& disc) {
  using PV = config::Discretization::PartialVolume;
  bool needed = disc.partial_volume != PV::None || disc.surface_correction;
  for (const auto& mat : mats) needed |= mat->influence_function() != Influence::Constant;
  if (!needed) return;
  m.bond_scale.assign(m.num_bonds(), 1.0f);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k];
      const BlockInfo& bi = m.blocks[m.block[i]];
      const BlockInfo& bj = m.blocks[m.block[j]];
      const double dx = m.x[3 * j] - m.x[3 * i], dy = m.x[3 * j + 1] - m.x[3 * i + 1],
                   dz = m.x[3 * j + 2] - m.x[3 * i + 2];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double delta = std::max(bi.horizon, bj.horizon);
      const Influence wi = mats[m.block[i]]->influence_function();
      const Influence w = wi == mats[m.block[j]]->influence_function() ? wi : Influence::Constant;
      double scale = influence(w, std::min(r, delta), delta);
      if (disc.partial_volume == PV::Linear) {
        // Linear ramp (LAMMPS, Madenci-Oterkus): 1 up to delta - dx/2, (delta + dx/2 - r)/dx
        // up to delta.
        const double h = 0.5 * std::max(bi.spacing, bj.spacing);
        if (r > delta - h) scale *= (delta + h - r) / (2 * h);
      } else if (disc.partial_volume == PV::Overlap) {
        scale *= overlap_fraction(r, delta, std::max(bi.spacing, bj.spacing), m.dimension);
      }
      m.bond_scale[k] = static_cast<float>(scale);
    }
}

// Energy-based surface correction (Madenci & Oterkus 2014, ch. 4): for each direction d, the
// strain energy density of a uniform stretch along d at node i, against the bulk value, gives
// g_d(i) = W_bulk / W_i; a bond takes G = [sum_d (n_d / gbar_d)^2]^(-1/2), gbar_d the mean of
// its ends' factors and n its unit direction.
void apply_surface_correction(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                              const config::Config& cfg, const par::Halo& halo) {
  for (std::size_t b = 0; b < mats.size(); ++b)
    if (mats[b]->state_based())
      throw InputError(cfg.blocks[b].loc,
                       "discretization.surface_correction applies to bond-based models (pmb); "
                       "the LPS dilatation is normalised by its numerical weighted volume");
  const int dims = m.dimension;
  const double thickness = cfg.discretization.thickness;
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  const std::size_t nloc = m.num_local();
  std::vector<double> g(static_cast<std::size_t>(dims) * nloc, 1.0);
  for (int d = 0; d < dims; ++d) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      const BlockInfo& blk = m.blocks[m.block[i]];
      const Material& mat = *mats[m.block[i]];
      const double c = mat.micromodulus(), delta = blk.horizon;
      // Bulk value of 1/4 c sum omega s^2 |xi| V for s = xi_d^2/|xi|^2 (unit strain): the
      // direction average of cos^4 is 4 pi/5 in 3D, 3 pi/4 in 2D.
      const double bulk = dims == 3 ? 0.25 * c * (4.0 * std::numbers::pi / 5.0) *
                                          influence_moment(mat.influence_function(), 3, delta)
                                    : 0.25 * c * thickness * (3.0 * std::numbers::pi / 4.0) *
                                          influence_moment(mat.influence_function(), 2, delta);
      double w = 0;
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        double xi[3];
        const double r2 = reference_bond(m, i, j, xi);
        const double s = xi[d] * xi[d] / r2;
        w += 0.25 * c * m.bond_scale[k] * s * s * std::sqrt(r2) * m.volume[j];
      }
      g[static_cast<std::size_t>(d) * nloc + i] = w > 0 ? bulk / w : 1.0;
    }
    halo.exchange(g.data() + static_cast<std::size_t>(d) * nloc, 1);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
      const std::size_t j = nbr[k];
      double xi[3];
      const double r2 = reference_bond(m, i, j, xi);
      double sum = 0;
      for (int d = 0; d < dims; ++d) {
        const double gbar = 0.5 * (g[static_cast<std::size_t>(d) * nloc + i] +
                                   g[static_cast<std::size_t>(d) * nloc + j]);
        sum += xi[d] * xi[d] / r2 / (gbar * gbar);
      }
      m.bond_scale[k] = static_cast<float>(m.bond_scale[k] / std::sqrt(sum));
    }
}

// Weighted volumes of state-based nodes: m_i = sum over intact bonds to state-based nodes of
// omega |xi|^2 V_j, or the continuum value where the material asks for it.
void compute_weighted_volumes(Model& m, const std::vector<std::unique_ptr<Material>>& mats,
                              const BondPairs& pairs, const par::Halo& halo,
                              const std::function<MaterialContext(std::size_t)>& context) {
  bool any = false;
  for (const auto& mat : mats) any |= mat->state_based() || mat->own_weighted_volume();
  if (!any) return;
  const std::size_t nloc = m.num_local();
  m.weighted_volume.assign(nloc, 0.0);
  m.dilatation.assign(nloc, 0.0);
  const auto& off = m.families.offset;
  const auto& nbr = m.families.neighbor;
  for (std::size_t b = 0; b < m.blocks.size(); ++b) {
    const Material& mat = *mats[b];
    const bool own = mat.own_weighted_volume();
    if (!mat.state_based() && !own) continue;
    const BlockInfo& blk = m.blocks[b];
    if (mat.analytic_weighted_volume()) {
      const double value = analytic_weighted_volume(mat.influence_function(), context(b));
      std::fill(m.weighted_volume.begin() + static_cast<std::ptrdiff_t>(blk.begin),
                m.weighted_volume.begin() + static_cast<std::ptrdiff_t>(blk.end), value);
      continue;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = blk.begin; i < blk.end; ++i) {
      double sum = 0;
      for (std::uint64_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        // LPS: bonds to every LPS block; the other state-based models: bonds within the block.
        if (!m.intact[k] || (own ? m.block[j] != b : !pairs.state_based[m.block[j]])) continue;
        double xi[3];
        const double r2 = reference_bond(m, i, j, xi);
        sum += (m.bond_scale.empty() ? 1.0 : m.bond_scale[k]) * r2 * m.volume[j];
      }
      // A node with no state-based bond keeps m = 1 (its dilatation stays 0).
      m.weighted_volume[i] = sum > 0 ? sum : 1.0;
    }
  }
  halo.exchange(m.weighted_volume, 1);
  m.inverse_weighted_volume.resize(nloc);
  for (std::size_t i = 0; i < nloc; ++i)
    m.inverse_weighted_volume[i] = m.weighted_volume[i] > 0 ? 1.0 / m.weighted_volume[i] : 0.0;
}

// Removes the bonds between blocks a and b (both directions) from the families.
std::size_t drop_bonds_between(Model& m, std::size_t a, std::size_t b) {
  auto& fam = m.families;
  std::vector<std::uint64_t> off(m.num_nodes + 1, 0);
  std::size_t at = 0, dropped = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const std::size_t bi = m.block[i];
    for (std::uint64_t k = fam.offset[i]; k < fam.offset[i + 1]; ++k) {
      const std::size_t bj = m.block[fam.neighbor[k]];
      if ((bi == a && bj == b) || (bi == b && bj == a)) {
        ++dropped;
        continue;
      }
      fam.neighbor[at++] = fam.neighbor[k];
    }
    off[i + 1] = at;
  }
  fam.neighbor.resize(at);
  fam.neighbor.shrink_to_fit();
  fam.offset = std::move(off);
  return dropped;
}

}  // namespace peridot
