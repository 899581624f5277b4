#include "peridot/solver/newton_krylov.hpp"

#include <fmt/format.h>
#include <petscksp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "peridot/parallel/comm.hpp"
#include "peridot/parallel/decomposition.hpp"
#include "peridot/solver/quasi_static.hpp"
#include "peridot/solver/tangent.hpp"

namespace peridot {

namespace {

void check(PetscErrorCode e, const char* what) {
  if (e != 0) throw std::runtime_error(fmt::format("PETSc: {} failed (error {})", what, e));
}

bool g_petsc_started = false;

// Before MPI's own finalisation (par::finalize runs it first), or at exit in a process that
// never calls par::finalize (a test binary): PETSc frees what it holds and, when it was PETSc
// that initialised MPI, finalises MPI.
void finalize_petsc() {
  PetscBool done = PETSC_FALSE;
  if (g_petsc_started && PetscFinalized(&done) == 0 && !done) PetscFinalize();
  g_petsc_started = false;
}

void initialize_petsc() {
  if (g_petsc_started) return;
  // Peridot keeps its own signal handlers (the run's interruption, the sanitizers'), and reads
  // no PETSc options file.
  check(PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr), "PetscOptionsSetValue");
  check(PetscOptionsSetValue(nullptr, "-skip_petscrc", nullptr), "PetscOptionsSetValue");
  check(PetscInitializeNoArguments(), "PetscInitialize");
  g_petsc_started = true;
  par::at_finalize(finalize_petsc);
  static const bool registered = std::atexit(finalize_petsc) == 0;
  (void)registered;
}

// y = K x for the shell matrix: the caller's product on the free rows, s x on the prescribed.
struct Shell {
  const NewtonKrylov::Product* product = nullptr;
  const std::vector<std::uint8_t>* fixed = nullptr;
  double scale = 1;
  std::vector<double> x, y;
};

PetscErrorCode shell_mult(Mat A, Vec xv, Vec yv) {
  void* ctx = nullptr;
  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(A, &ctx));
  Shell& s = *static_cast<Shell*>(ctx);
  const PetscScalar* xa = nullptr;
  PetscScalar* ya = nullptr;
  PetscCall(VecGetArrayRead(xv, &xa));
  const std::size_t n = s.fixed->size();
  for (std::size_t d = 0; d < n; ++d) s.x[d] = (*s.fixed)[d] ? 0.0 : xa[d];
  (*s.product)(s.x.data(), s.y.data());
  PetscCall(VecGetArray(yv, &ya));
  for (std::size_t d = 0; d < n; ++d) ya[d] = (*s.fixed)[d] ? s.scale * xa[d] : s.y[d];
  PetscCall(VecRestoreArray(yv, &ya));
  PetscCall(VecRestoreArrayRead(xv, &xa));
  PetscFunctionReturn(0);
}

// The preconditioner: an inner PC on the assembled matrix alone. (As the KSP's own PC, GAMG
// would smooth the finest level with the operator, a force evaluation per smoothing step.)
PetscErrorCode shell_pc_apply(PC pc, Vec x, Vec y) {
  void* ctx = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  PetscCall(PCApply(static_cast<PC>(ctx), x, y));
  PetscFunctionReturn(0);
}

}  // namespace

struct NewtonKrylov::Impl {
  KrylovOptions opts;
  std::vector<std::uint8_t> fixed;
  PetscInt n_local = 0, first = 0;  // owned rows, and the first one's global number
  std::vector<std::int64_t> row_index, col_index;
  Mat A = nullptr, P = nullptr;
  KSP ksp = nullptr;
  PC inner = nullptr;  // on P alone
  Vec b = nullptr, x = nullptr;
  Shell shell;
  bool valid = false;
  long base_iterations = 0;

  ~Impl() {
    PetscBool done = PETSC_TRUE;
    if (PetscFinalized(&done) != 0 || done) return;
    if (ksp) KSPDestroy(&ksp);
    if (inner) PCDestroy(&inner);
    if (A) MatDestroy(&A);
    if (P) MatDestroy(&P);
    if (b) VecDestroy(&b);
    if (x) VecDestroy(&x);
  }

  // The preconditioner's matrix at the model's state.
  void assemble(const Model& m, const BondPairs& pairs) {
    std::vector<std::vector<Eigen::Triplet<double>>> rows;
    assemble_tangent_rows(m, pairs, row_index, col_index, false, rows, opts.radius_spacings);
    // The prescribed rows' scale: the mean diagonal over every rank.
    double diag = 0, count = 0;
    for (const auto& r : rows)
      for (const auto& t : r)
        if (t.row() == t.col()) {
          diag += std::abs(t.value());
          count += 1;
        }
    std::vector<double> sums = par::allgatherv(std::vector<double>{diag, count});
    diag = count = 0;
    for (std::size_t k = 0; k < sums.size(); k += 2) {
      diag += sums[k];
      count += sums[k + 1];
    }
    shell.scale = count > 0 && diag > 0 ? diag / count : 1.0;
    // Preallocation: per row, entries in this rank's columns and in the others' (+1 for the
    // diagonal, always set).
    std::vector<PetscInt> dnz(static_cast<std::size_t>(n_local), 1), onz(dnz.size(), 0);
    for (const auto& r : rows)
      for (const auto& t : r) {
        const auto row = static_cast<std::size_t>(t.row() - first);
        const bool own = t.col() >= first && t.col() < first + n_local;
        (own ? dnz : onz)[row] += t.row() == t.col() ? 0 : 1;
      }
    if (P) MatDestroy(&P);
    check(MatCreate(PETSC_COMM_WORLD, &P), "MatCreate");
    check(MatSetSizes(P, n_local, n_local, PETSC_DETERMINE, PETSC_DETERMINE), "MatSetSizes");
    check(MatSetType(P, MATAIJ), "MatSetType");
    check(MatSetBlockSize(P, 3), "MatSetBlockSize");
    check(MatSeqAIJSetPreallocation(P, 0, dnz.data()), "MatSeqAIJSetPreallocation");
    check(MatMPIAIJSetPreallocation(P, 0, dnz.data(), 0, onz.data()), "MatMPIAIJSetPreallocation");
    check(MatSetOption(P, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
    std::vector<PetscInt> cols;
    std::vector<PetscScalar> vals;
    for (const auto& r : rows) {
      for (std::size_t a = 0; a < r.size();) {
        std::size_t e = a;
        cols.clear();
        vals.clear();
        for (; e < r.size() && r[e].row() == r[a].row(); ++e) {
          cols.push_back(static_cast<PetscInt>(r[e].col()));
          vals.push_back(r[e].value());
        }
        const PetscInt row = static_cast<PetscInt>(r[a].row());
        check(MatSetValues(P, 1, &row, static_cast<PetscInt>(cols.size()), cols.data(), vals.data(),
                           ADD_VALUES),
              "MatSetValues");
        a = e;
      }
    }
    // The prescribed rows, and a small shift that keeps rigid-body modes of unconstrained
    // directions solvable (as `newton` does).
    for (PetscInt k = 0; k < n_local; ++k) {
      const PetscInt row = first + k;
      const double v = (fixed[static_cast<std::size_t>(k)] ? 1.0 : 1e-9) * shell.scale;
      check(MatSetValue(P, row, row, v, ADD_VALUES), "MatSetValue");
    }
    check(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    if (opts.preconditioner == KrylovOptions::Preconditioner::Gamg) {
      // Rigid-body modes from the owned nodes' positions.
      Vec coords = nullptr;
      check(VecCreateMPI(PETSC_COMM_WORLD, n_local, PETSC_DETERMINE, &coords), "VecCreateMPI");
      check(VecSetBlockSize(coords, 3), "VecSetBlockSize");
      PetscScalar* c = nullptr;
      check(VecGetArray(coords, &c), "VecGetArray");
      for (PetscInt k = 0; k < n_local; ++k) c[k] = m.x[static_cast<std::size_t>(k)];
      check(VecRestoreArray(coords, &c), "VecRestoreArray");
      MatNullSpace nsp = nullptr;
      check(MatNullSpaceCreateRigidBody(coords, &nsp), "MatNullSpaceCreateRigidBody");
      check(MatSetNearNullSpace(P, nsp), "MatSetNearNullSpace");
      MatNullSpaceDestroy(&nsp);
      VecDestroy(&coords);
    }
  }

  void setup_ksp() {
    check(KSPCreate(PETSC_COMM_WORLD, &ksp), "KSPCreate");
    check(KSPSetType(ksp, KSPGMRES), "KSPSetType");
    check(KSPGMRESSetRestart(ksp, 100), "KSPGMRESSetRestart");
    check(PCCreate(PETSC_COMM_WORLD, &inner), "PCCreate");
    check(PCSetType(inner, opts.preconditioner == KrylovOptions::Preconditioner::Gamg ? PCGAMG
                                                                                      : PCBJACOBI),
          "PCSetType");
    PC pc = nullptr;
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    check(PCSetType(pc, PCSHELL), "PCSetType");
    check(PCShellSetContext(pc, inner), "PCShellSetContext");
    check(PCShellSetApply(pc, shell_pc_apply), "PCShellSetApply");
    // PETSc's own options (PETSC_OPTIONS) may tune them further: the prefix qs_ for the Krylov
    // solver, qs_inner_ for the preconditioner.
    check(KSPSetOptionsPrefix(ksp, "qs_"), "KSPSetOptionsPrefix");
    check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
    check(PCSetOptionsPrefix(inner, "qs_inner_"), "PCSetOptionsPrefix");
    // GAMG smooths each level with one Chebyshev step, not PETSc's two, unless PETSC_OPTIONS
    // says otherwise: a V-cycle then costs 3 products with the finest matrix instead of 5, for
    // about as many GMRES iterations per Newton iteration with the sparser matrix (the 3D
    // SEN(B): 15.3 before and after; docs/performance.md).
    PetscBool given = PETSC_FALSE;
    check(PetscOptionsHasName(nullptr, "qs_inner_", "-mg_levels_ksp_max_it", &given),
          "PetscOptionsHasName");
    if (!given && opts.preconditioner == KrylovOptions::Preconditioner::Gamg)
      check(PetscOptionsSetValue(nullptr, "-qs_inner_mg_levels_ksp_max_it", "1"),
            "PetscOptionsSetValue");
    check(PCSetFromOptions(inner), "PCSetFromOptions");
  }
};

NewtonKrylov::NewtonKrylov(const Model& m, const std::vector<std::uint8_t>& fixed,
                           KrylovOptions opts)
    : impl_(std::make_unique<Impl>()) {
  initialize_petsc();
  Impl& I = *impl_;
  I.opts = opts;
  const std::size_t n = m.num_nodes;
  I.fixed.assign(fixed.begin(), fixed.begin() + static_cast<std::ptrdiff_t>(3 * n));
  I.n_local = static_cast<PetscInt>(3 * n);
  const std::vector<std::int64_t> counts =
      par::allgatherv(std::vector<std::int64_t>{static_cast<std::int64_t>(n)});
  std::int64_t offset = 0, total = 0;
  for (int r = 0; r < static_cast<int>(counts.size()); ++r) {
    if (r < par::rank()) offset += counts[static_cast<std::size_t>(r)];
    total += counts[static_cast<std::size_t>(r)];
  }
  if (3 * total > static_cast<std::int64_t>(PETSC_MAX_INT))
    throw std::runtime_error(fmt::format(
        "newton_krylov: {} dofs are more than this PETSc's indices address", 3 * total));
  I.first = static_cast<PetscInt>(3 * offset);
  // Rows: every free dof of an owned node; columns: those and the ghosts' (their owners'
  // numbers, received through the halo).
  I.row_index.assign(3 * n, -1);
  std::vector<double> col(3 * m.num_local(), -1.0);
  for (std::size_t d = 0; d < 3 * n; ++d)
    if (!I.fixed[d]) {
      I.row_index[d] = I.first + static_cast<std::int64_t>(d);
      col[d] = static_cast<double>(I.row_index[d]);
    }
  if (m.halo && !m.halo->empty()) m.halo->exchange(col, 3);
  I.col_index.resize(col.size());
  for (std::size_t d = 0; d < col.size(); ++d) I.col_index[d] = static_cast<std::int64_t>(col[d]);
  I.shell.fixed = &I.fixed;
  I.shell.x.assign(3 * n, 0.0);
  I.shell.y.assign(3 * n, 0.0);
  check(MatCreateShell(PETSC_COMM_WORLD, I.n_local, I.n_local, PETSC_DETERMINE, PETSC_DETERMINE,
                       &I.shell, &I.A),
        "MatCreateShell");
  check(MatShellSetOperation(I.A, MATOP_MULT, reinterpret_cast<void (*)(void)>(shell_mult)),
        "MatShellSetOperation");
  check(VecCreateMPI(PETSC_COMM_WORLD, I.n_local, PETSC_DETERMINE, &I.b), "VecCreateMPI");
  check(VecDuplicate(I.b, &I.x), "VecDuplicate");
  I.setup_ksp();
}

NewtonKrylov::~NewtonKrylov() = default;

void NewtonKrylov::reset() {
  impl_->valid = false;
}

NewtonKrylov::Result NewtonKrylov::solve(const Model& m, const BondPairs& pairs,
                                         const Product& product, const std::vector<double>& rhs,
                                         std::vector<double>& du, double rtol) {
  Impl& I = *impl_;
  Result out;
  I.shell.product = &product;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool rebuild = !I.valid;
    if (rebuild) {
      I.assemble(m, pairs);
      ++builds_;
      out.rebuilt = true;
      check(KSPSetOperators(I.ksp, I.A, I.P), "KSPSetOperators");
      check(PCSetOperators(I.inner, I.P, I.P), "PCSetOperators");
      check(PCSetUp(I.inner), "PCSetUp");
      // -qs_inner_pc_view prints the preconditioner (GAMG's levels and their sizes).
      check(PCViewFromOptions(I.inner, nullptr, "-pc_view"), "PCViewFromOptions");
    }
    check(KSPSetTolerances(I.ksp, rtol, 0.0, PETSC_DEFAULT, 2000), "KSPSetTolerances");
    PetscScalar* ba = nullptr;
    check(VecGetArray(I.b, &ba), "VecGetArray");
    for (PetscInt k = 0; k < I.n_local; ++k)
      ba[k] = I.fixed[static_cast<std::size_t>(k)] ? 0.0 : rhs[static_cast<std::size_t>(k)];
    check(VecRestoreArray(I.b, &ba), "VecRestoreArray");
    check(VecSet(I.x, 0.0), "VecSet");
    check(KSPSolve(I.ksp, I.b, I.x), "KSPSolve");
    PetscInt its = 0;
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    check(KSPGetIterationNumber(I.ksp, &its), "KSPGetIterationNumber");
    check(KSPGetConvergedReason(I.ksp, &reason), "KSPGetConvergedReason");
    out.iterations += its;
    if (reason > 0) {
      if (rebuild) I.base_iterations = its;
      // A kept preconditioner that has grown slow is assembled anew for the next solve.
      I.valid = its <= 2 * I.base_iterations + 20;
      const PetscScalar* xa = nullptr;
      check(VecGetArrayRead(I.x, &xa), "VecGetArrayRead");
      du.assign(xa, xa + I.n_local);
      check(VecRestoreArrayRead(I.x, &xa), "VecRestoreArrayRead");
      out.ok = true;
      return out;
    }
    out.message = fmt::format("the Krylov solver stopped after {} iterations ({})", its,
                              KSPConvergedReasons[reason]);
    I.valid = false;
    if (rebuild) break;  // a fresh preconditioner failed too
  }
  return out;
}

}  // namespace peridot

// The method's Newton direction (QuasiStaticSolver::newton calls it through linear_solve):
// the matrix-free product is a force evaluation at u + h x, the bonds held.
namespace peridot {

bool QuasiStaticSolver::krylov_solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& du, double rtol) {
  const std::size_t n3 = 3 * m_.num_nodes;
  if (!krylov_) krylov_ = std::make_shared<NewtonKrylov>(m_, fixed_, opts_.krylov);
  std::vector<double> b(n3, 0.0), x;
  for (std::size_t d = 0; d < n3; ++d)
    if (free_index_[d] >= 0) b[d] = rhs[free_index_[d]];
  const std::vector<double> u0 = m_.u, f0 = m_.f;
  double spacing = std::numeric_limits<double>::infinity();
  for (const auto& blk : m_.blocks) spacing = std::min(spacing, blk.spacing);
  double umax = 0;
  for (std::size_t d = 0; d < n3; ++d)
    if (!fixed_[d]) umax = std::max(umax, std::abs(u0[d]));
  umax = par::max(umax);
  const NewtonKrylov::Product product = [&](const double* xin, double* y) {
    double xmax = 0;
    for (std::size_t d = 0; d < n3; ++d) xmax = std::max(xmax, std::abs(xin[d]));
    xmax = par::max(xmax);  // every rank is in the product (a collective of the solver)
    if (xmax == 0) {
      std::fill(y, y + n3, 0.0);
      return;
    }
    const double h = 1e-7 * std::max(umax, spacing) / xmax;
    for (std::size_t d = 0; d < n3; ++d) m_.u[d] = fixed_[d] ? u0[d] : u0[d] + h * xin[d];
    forces();
    for (std::size_t d = 0; d < n3; ++d)
      y[d] = fixed_[d] ? 0.0 : -(m_.f[d] - f0[d]) * m_.volume[d / 3] / h;
  };
  const NewtonKrylov::Result r = krylov_->solve(m_, pairs_, product, b, x, rtol);
  m_.u = u0;
  m_.f = f0;
  linear_iterations_ += r.iterations;
  if (!r.ok) {
    linear_message_ = r.message;
    return false;
  }
  for (std::size_t d = 0; d < n3; ++d)
    if (free_index_[d] >= 0) du[free_index_[d]] = x[d];
  return true;
}

}  // namespace peridot
