#pragma once
// The tangent stiffness of the peridynamic force, assembled analytically for the quasi-static
// Newton solver: K = -d(f V)/du over the free degrees of freedom, f the force density of the
// intact bonds at the current displacement (bond failure held off), V the node volume.
//
// Bond-based (PMB) bond i-j, deformed bond y, n = y/|y|, s its stretch, c w the weighted
// micromodulus:      d f_i / d u_j = c w V_j [ n n^T / |xi| + s (I - n n^T) / |y| ] = -d f_i/d u_i.
// State-based (LPS): f_i = sum_j V_j t_ij n_ij with
//   t_ij = w_ij [ |xi| (a_i theta_i / m_i + a_j theta_j / m_j) + e_ij (b_i / m_i + b_j / m_j) ],
//   theta_i = q sum_k w_ik |xi_ik| e_ik V_k / m_i  (q = 3 in 3D, 2 in 2D),
// so d f_i/du = sum_j V_j [ n_ij dt_ij/du + t_ij (I - n n^T)/|y| d(u_j - u_i)/du ], and the
// dilatation terms couple node i with its neighbours' neighbours (a stencil of radius 2 delta).
// The matrix is symmetric (the forces derive from an energy); it is assembled row by row.
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

// The rows of the owned nodes as triplets (row, column, value), rows[i] those of node i:
// row_index[3 i + c] numbers the row of dof (i, c) of an owned node, col_index[3 l + c] the
// column of dof (l, c) of any local node (owned or ghost); -1 leaves a row or column out.
// neighbour_dilatation: the coupling through a neighbour j's dilatation (the 2 delta stencil of
// LPS); it needs j's family, so it is left out for ghosts, and everywhere when false.
// keep_spacings > 0 (a preconditioner's sparser matrix): a bond longer than this many of the
// larger of its two ends' block spacings (reference length, 1e-9 relative slack) couples nothing.
// Its stiffness leaves both its off-diagonal block and its share of the diagonal, so each row still
// sums to zero (the rigid translations stay in the null space); it still counts in the dilatations
// and in a state node's coefficient of its own dilatation. 0 keeps every bond (the tangent).
void assemble_tangent_rows(const Model& m, const BondPairs& pairs,
                           const std::vector<std::int64_t>& row_index,
                           const std::vector<std::int64_t>& col_index, bool neighbour_dilatation,
                           std::vector<std::vector<Eigen::Triplet<double>>>& rows,
                           double keep_spacings = 0.0);

// One process: K over the free dofs.
// free_index[3 i + c]: the row of dof (i, c), or -1 when prescribed; n_free rows in all.
void assemble_tangent(const Model& m, const BondPairs& pairs,
                      const std::vector<std::int64_t>& free_index, std::int64_t n_free,
                      Eigen::SparseMatrix<double>& K);

}  // namespace peridot
