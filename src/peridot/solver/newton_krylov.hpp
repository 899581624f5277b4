#pragma once
// The linear solver of the quasi-static method newton_krylov (solver/quasi_static.hpp): each
// Newton iteration's K du = f V solved by a PETSc Krylov method, distributed over the ranks
// with Peridot's own partition. Only in a build with PETSc (PERIDOT_HAVE_PETSC; Debian's
// libpetsc-real-dev); the deck refuses the method otherwise.
//
// The system has 3 rows per owned node, numbered rank by rank in the partition's order
// (3 (offset_r + i) + c, offset_r the nodes of the ranks before r); a prescribed dof's row is
// s du = 0 (s the mean diagonal of the tangent), so that the rows keep blocks of 3 for the
// algebraic multigrid and its rigid-body near null space.
//
// - The operator is matrix-free: K x = -(f(u + h x) - f(u)) V / h (the product the caller
//   gives, one force evaluation with the bonds held, h = 1e-7 max(|u|_max, dx) / |x|_max). It
//   is the whole tangent of any material, distributed as the forces are.
// - The preconditioner is the assembled tangent (solver/tangent.hpp) as a PETSc MatMPIAIJ, each
//   rank its own rows, preallocated from the rows' entries; a ghost's column is its owner's
//   number (received through the halo). It leaves out the coupling through a neighbour's
//   dilatation (LPS): that 2 delta stencil would take ten times the memory, and a ghost's
//   family is not on its neighbour's rank. It is sparser than the tangent: a bond longer than
//   KrylovOptions::radius_spacings block spacings couples nothing in it (its rows still sum
//   to zero; tangent.hpp). PETSc's GAMG (smoothed aggregation, the rigid-body modes from the
//   nodes' positions, one Chebyshev step per level unless PETSC_OPTIONS says otherwise) or
//   block Jacobi (ILU(0) on each rank's block) works on it.
// - GMRES (restart 100) to a relative residual the caller asks for (inexact Newton).
// - The preconditioner is kept across iterations, bond breaks and load steps while the Krylov
//   iterations stay below twice those of its first solve plus 20 (as `newton` keeps its LDLT
//   factorisation); otherwise, or when a solve fails, it is assembled anew.
//
// PETSc is initialised once, on first use, on Peridot's MPI (or its own MPI_Init in a
// process that was not launched by mpirun), and finalised before MPI (par::finalize, or at exit).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "peridot/material/material.hpp"
#include "peridot/model/model.hpp"

namespace peridot {

struct KrylovOptions {
  enum class Preconditioner { Gamg, BlockJacobi };
  Preconditioner preconditioner = Preconditioner::Gamg;
  // The preconditioner's matrix keeps the bonds no longer than this many of the larger of their
  // two ends' block spacings (0: all of them); the operator keeps every bond.
  double radius_spacings = 2.0;
};

class NewtonKrylov {
 public:
  // fixed[3 i + c]: 1 for a prescribed dof of owned node i.
  NewtonKrylov(const Model& m, const std::vector<std::uint8_t>& fixed, KrylovOptions opts);
  ~NewtonKrylov();
  NewtonKrylov(const NewtonKrylov&) = delete;
  NewtonKrylov& operator=(const NewtonKrylov&) = delete;

  // product(x, y): y = K x over the free dofs (3 per owned node; x's prescribed entries are 0,
  // and y's are not read).
  using Product = std::function<void(const double* x, double* y)>;
  struct Result {
    bool ok = false;
    long iterations = 0;   // Krylov iterations
    bool rebuilt = false;  // the preconditioner was assembled for this solve
    std::string message;
  };
  // K du = rhs (3 per owned node, prescribed entries 0) to ||K du - rhs|| <= rtol ||rhs||, at
  // the model's state (the preconditioner's tangent); du: 3 per owned node.
  Result solve(const Model& m, const BondPairs& pairs, const Product& product,
               const std::vector<double>& rhs, std::vector<double>& du, double rtol);
  // The next solve assembles the preconditioner anew.
  void reset();
  long preconditioner_builds() const { return builds_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long builds_ = 0;
};

}  // namespace peridot
