#pragma once
// The surface of a body made of cubic lattices, as facets of the lattice cells (the surface that
// pressures push on, loading/loads.hpp).
//
// A node at lattice point p (its position before jitter) of spacing dx owns the cell
// |x - p|_inf <= dx/2. Its facet in direction s e_k (s = +1 or -1; k = x, y, z, or x, y in 2D) is
// exposed when no node of the body lies in the neighbouring cell, |q - (p + s dx e_k)|_inf < dx/2.
// An exposed facet has outward unit normal s e_k and area dx^2 (dx times the thickness in 2D). On
// one lattice the facets of all the nodes make a closed staircase surface; docs/theory.md says
// why a uniform pressure on it has zero resultant.
#include <cstdint>
#include <span>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot {

// Bit of the facet in direction s e_k: bit 2k for s = +1, 2k + 1 for s = -1.
constexpr std::uint8_t facet_bit(int k, int s) {
  return std::uint8_t(1u << (2 * k + (s > 0 ? 0 : 1)));
}

// Per node, the bits of its exposed facets. position: every node of the body (lattice points,
// before jitter); spacing: per node, its lattice's spacing (> 0). Depends only on the positions
// and spacings, not on their order. A facet of node i is exposed where no point lies in the
// open cube of half-width spacing/2 about the neighbouring lattice point, so it depends only on
// the points within 1.5 of i's spacings of it on each axis (sqrt(1.5^2 + 2 0.5^2) = 1.66 in
// distance): with query, the bits of the first `query` nodes alone (the region setup's owned
// nodes, among their neighbours). bucket: the side of the search's buckets (0: the smallest
// spacing given); the result does not depend on it but where a point lies within rounding of a
// cube's face, so both setups pass the deck's smallest spacing.
std::vector<std::uint8_t> exposed_facets(std::span<const Vec3> position,
                                         std::span<const double> spacing, int dimension,
                                         std::size_t query = std::size_t(-1), double bucket = 0);

// The reach of those points, in spacings: above the 1.5 per axis (and the 1.66 in distance) of
// every point that decides a node's facets.
inline constexpr double kFacetReach = 1.6584;  // > sqrt(2.75) = 1.65831

}  // namespace peridot
