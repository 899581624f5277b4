// The quasi-static method newton_krylov (solver/newton_krylov.hpp, PETSc) against newton with
// Eigen's LDLT: the same equilibria, load step by load step, to the solver tolerance, for PMB and
// LPS and both preconditioners; and the same answers on 1, 2 and 3 ranks (runs of `peridot run`
// under mpirun, compared frame by frame by node id). Its own binary (peridot_petsc_tests) with a
// main that initialises and finalises MPI as `peridot` does, since PETSc runs over MPI.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/post/csv.hpp"
#include "peridot/post/frames.hpp"
#include "peridot/problem/problem.hpp"
#include "peridot/run/quasi_static_run.hpp"

namespace peridot {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << "cannot read " << p;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The intact bonds whose stretch is past s0 (the bars' critical stretch) at the model's state.
std::size_t intact_past_critical(const Model& m, double s0 = 4.0e-3) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::size_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      if (!m.intact[k]) continue;
      const std::size_t j = m.families.neighbor[k];
      double len0 = 0, len = 0;
      for (int c = 0; c < 3; ++c) {
        const double xi = m.x[3 * j + c] - m.x[3 * i + c];
        const double eta = m.u[3 * j + c] - m.u[3 * i + c];
        len0 += xi * xi;
        len += (xi + eta) * (xi + eta);
      }
      n += std::sqrt(len) / std::sqrt(len0) - 1 > s0;
    }
  return n;
}

struct Solved {
  std::vector<double> u;                      // the last step's displacements
  std::vector<std::vector<double>> reaction;  // per load step
  std::size_t broken = 0;
  long krylov_iterations = 0;
  std::vector<std::uint8_t> intact;       // the last step's bond states
  std::vector<std::size_t> broken_after;  // broken bonds after each load step
  std::vector<std::size_t> past_after;    // intact bonds past s0 after each load step
  std::vector<LoadStepReport> reports;    // per load step
  long newton_breaks = 0, break_passes = 0, iterations = 0, fallbacks = 0;
};

// fallbacks: whether a Newton solve may fall back to relaxation.
Solved solve(const std::string& yaml, long steps, bool fallbacks = false) {
  const config::Config cfg = config::parse_deck(yaml, "test.yaml", ".");
  std::unique_ptr<Problem> prob = build_problem(cfg);
  QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, prob->steps));
  Solved out;
  qs.initialize(false);
  for (long s = 0; s < steps; ++s) {
    const LoadStepReport rep = qs.step(false);
    EXPECT_TRUE(rep.converged) << cfg.solver.method << ", step " << s + 1 << ": " << rep.message;
    if (!fallbacks) {
      EXPECT_EQ(rep.fallbacks, 0) << cfg.solver.method << ", step " << s + 1 << ": " << rep.message;
    }
    out.reaction.push_back(qs.reaction());
    out.broken_after.push_back(count_broken(prob->model));
    out.past_after.push_back(intact_past_critical(prob->model));
    out.reports.push_back(rep);
    out.newton_breaks += rep.newton_breaks;
    out.break_passes += rep.break_passes;
    out.iterations += rep.iterations;
    out.fallbacks += rep.fallbacks;
  }
  out.intact = prob->model.intact;
  out.u.assign(prob->model.u.begin(),
               prob->model.u.begin() + static_cast<std::ptrdiff_t>(3 * prob->model.num_nodes));
  out.broken = count_broken(prob->model);
  out.krylov_iterations = qs.linear_iterations();
  return out;
}

// A bar fixed at one end and pulled at the other (displacement), with a notch that lets bonds
// break in the last steps.
std::string bar(const std::string& material, const std::string& solver) {
  return "discretization: {spacing: 1.0e-3, horizon_factor: 3.015}\n"
         "blocks:\n"
         "  - {name: bar, material: m, shape: {box: {min: [0, 0, 0], max: [0.02, 0.008, "
         "0.004]}}}\n"
         "materials:\n  m: " +
         material +
         "\n"
         "precracks:\n"
         "  - {rectangle: {corner: [0.0095, -1, -1], edge1: [0, 1.004, 0], edge2: [0, 0, 3]}}\n"
         "node_sets:\n"
         "  left: {block: bar, box: {min: [0, 0, 0], max: [0.0025, 0.008, 0.004]}}\n"
         "  right: {block: bar, box: {min: [0.0175, 0, 0], max: [0.02, 0.008, 0.004]}}\n"
         "boundary_conditions:\n"
         "  - {node_set: left, displacement: [0, 0, 0]}\n"
         "  - {node_set: right, displacement: {x: \"1.0e-4 * t\", y: \"2.0e-5 * t\", z: \"0\"}}\n"
         "solver: {type: quasi_static, steps: 4, tolerance: 1.0e-9, " +
         solver + "}\n";
}

constexpr const char* kPmb =
    "{model: pmb, density: 1200, youngs_modulus: 3.0e9, failure: {critical_stretch: 4.0e-3}}";
constexpr const char* kLps =
    "{model: lps, density: 1200, bulk_modulus: 3.9e9, shear_modulus: 0.93e9, failure: "
    "{critical_stretch: 4.0e-3}}";

void expect_same_equilibria(const char* material, const std::string& krylov) {
  const Solved ref = solve(bar(material, "method: newton"), 4);
  const Solved nk = solve(bar(material, "method: newton_krylov, " + krylov), 4);
  ASSERT_EQ(ref.u.size(), nk.u.size());
  double du = 0;
  for (std::size_t d = 0; d < ref.u.size(); ++d) du = std::max(du, std::abs(ref.u[d] - nk.u[d]));
  const double rel_u = du / max_abs(ref.u);
  double rel_r = 0;
  for (std::size_t s = 0; s < ref.reaction.size(); ++s) {
    double dr = 0;
    for (std::size_t k = 0; k < ref.reaction[s].size(); ++k)
      dr = std::max(dr, std::abs(ref.reaction[s][k] - nk.reaction[s][k]));
    rel_r = std::max(rel_r, dr / max_abs(ref.reaction[s]));
  }
  std::printf(
      "%s, %s: %zu bonds broken; %ld Krylov iterations; max |du|/max |u| = %.3g, "
      "max |dR|/max |R| = %.3g\n",
      material, krylov.c_str(), ref.broken, nk.krylov_iterations, rel_u, rel_r);
  EXPECT_GT(ref.broken, 0u) << "the test should break bonds";
  EXPECT_EQ(ref.broken, nk.broken);
  EXPECT_GT(nk.krylov_iterations, 0);
  EXPECT_LT(rel_u, 1e-6);
  EXPECT_LT(rel_r, 1e-6);
}

// break_during_newton: bonds that break at Newton's iterates (below the relative residual
// given) instead of only at equilibrium reach the same crack in this bar, bond for bond, and the
// same equilibria, load step by load step, to the solver tolerance, with fewer break passes.
// The bar's notch is a step load: the whole ligament breaks in one load step, row by row.
void expect_same_crack_breaking_in_newton(const char* material, const std::string& method) {
  const std::string deck = replace(bar(material, "method: " + method), "steps: 4", "steps: 3");
  const Solved ref = solve(deck, 3);
  const Solved in = solve(replace(deck, "steps: 3", "steps: 3, break_during_newton: 1.0e-3"), 3);
  std::printf(
      "%s: at equilibrium %zu bonds broken, %ld break passes, %ld iterations, %ld Krylov; "
      "in Newton %zu broken, %ld break passes + %ld in Newton, %ld iterations, %ld Krylov\n",
      method.c_str(), ref.broken, ref.break_passes, ref.iterations, ref.krylov_iterations,
      in.broken, in.break_passes, in.newton_breaks, in.iterations, in.krylov_iterations);
  EXPECT_GT(ref.break_passes, 2) << "the test should break bonds over several passes";
  EXPECT_GT(in.newton_breaks, 0) << "bonds should break at Newton's iterates";
  EXPECT_LT(in.break_passes, ref.break_passes);
  EXPECT_EQ(ref.broken_after, in.broken_after);
  ASSERT_EQ(ref.intact.size(), in.intact.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < ref.intact.size(); ++k) differ += ref.intact[k] != in.intact[k];
  EXPECT_EQ(differ, 0u) << "bonds in a different state";
  double du = 0;
  for (std::size_t d = 0; d < ref.u.size(); ++d) du = std::max(du, std::abs(ref.u[d] - in.u[d]));
  EXPECT_LT(du / max_abs(ref.u), 1e-6);
  for (std::size_t s = 0; s < ref.reaction.size(); ++s) {
    double dr = 0;
    for (std::size_t k = 0; k < ref.reaction[s].size(); ++k)
      dr = std::max(dr, std::abs(ref.reaction[s][k] - in.reaction[s][k]));
    EXPECT_LT(dr, 1e-6 * max_abs(ref.reaction[s])) << "step " << s + 1;
  }
}

// max_break_passes caps the bonds that break at Newton's iterates as it caps the re-solves
// after breaking at equilibrium: each iterate that broke bonds is one pass. In the notched bar
// the ligament breaks in one load step, row by row; with max_break_passes 2 that step breaks
// bonds at 2 iterates (or passes) only, says so (break_capped: the run's "(capped)" warning),
// ends in equilibrium with bonds past their critical stretch left intact, and runs a bounded
// number of Newton iterations: at most (max_break_passes + 1) x max_iterations, since each
// break restarts the iteration limit of its solve. The steps after it go on breaking.
void expect_capped_in_newton(const char* material, const std::string& method) {
  const std::string deck = replace(
      bar(material, "method: " + method + ", break_during_newton: 1.0e-3"), "steps: 4", "steps: 3");
  const Solved open = solve(deck, 3);
  const long cap = 2, max_iterations = 10;
  const Solved capped = solve(replace(deck, "steps: 3",
                                      fmt::format("steps: 3, max_break_passes: {}, "
                                                  "max_iterations: {}",
                                                  cap, max_iterations)),
                              3);
  long most = 0;  // the most passes of one step without the cap
  for (std::size_t s = 0; s < open.reports.size(); ++s) {
    const LoadStepReport& r = open.reports[s];
    std::printf("%s, no cap: step %zu: %ld iterations, %ld break passes + %ld in Newton%s\n",
                method.c_str(), s + 1, r.iterations, r.break_passes, r.newton_breaks,
                r.break_capped ? " (capped)" : "");
    EXPECT_FALSE(r.break_capped);
    EXPECT_EQ(open.past_after[s], 0u) << "step " << s + 1;
    most = std::max(most, r.break_passes + r.newton_breaks);
  }
  EXPECT_GT(most, cap) << "the crack should need more than the cap's passes in a step";
  long capped_steps = 0;
  for (std::size_t s = 0; s < capped.reports.size(); ++s) {
    const LoadStepReport& r = capped.reports[s];
    std::printf(
        "%s, max_break_passes %ld: step %zu: %ld iterations, %ld break passes + %ld in "
        "Newton%s, %zu broken, %zu intact past s0\n",
        method.c_str(), cap, s + 1, r.iterations, r.break_passes, r.newton_breaks,
        r.break_capped ? " (capped)" : "", capped.broken_after[s], capped.past_after[s]);
    EXPECT_LE(r.break_passes + r.newton_breaks, cap) << "step " << s + 1;
    EXPECT_LE(r.iterations, (cap + 1) * max_iterations) << "step " << s + 1;
    EXPECT_LT(r.residual, 1e-9) << "step " << s + 1;
    if (r.break_capped) {
      ++capped_steps;
      EXPECT_EQ(r.break_passes + r.newton_breaks, cap) << "step " << s + 1;
    } else {
      EXPECT_EQ(capped.past_after[s], 0u) << "step " << s + 1;
    }
  }
  EXPECT_GT(capped_steps, 0) << "the cap should stop the breaking in a step";
  // The capped step left bonds past their critical stretch to the next step.
  std::size_t left = 0;
  for (std::size_t s = 0; s < capped.reports.size(); ++s)
    if (capped.reports[s].break_capped) left = std::max(left, capped.past_after[s]);
  EXPECT_GT(left, 0u);
}

// tests/mpi/newton_krylov.yaml: method newton on one process (LDLT), against newton_krylov on
// 1 and 3 ranks and newton on 2 (there the distributed newton_krylov), and newton_krylov with
// break_during_newton on 2 and 3 ranks: every frame's
// displacements (by node id) and damage, and the history's reactions and broken bonds. First in
// the file: once this process has run PETSc (the tests below), MPI's environment would pass to
// the mpirun it starts.
TEST(NewtonKrylov, SameAnswersOnOneTwoAndThreeRanks) {
  const fs::path out = fs::path(PERIDOT_TEST_OUT) / "newton_krylov_ranks";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string deck = read_text(fs::path(PERIDOT_SOURCE_DIR) / "tests/mpi/newton_krylov.yaml");
  const fs::path newton = out / "newton.yaml", krylov = out / "newton_krylov.yaml",
                 breaking = out / "newton_krylov_breaking.yaml";
  std::ofstream(newton) << deck;
  std::ofstream(krylov) << replace(deck, "method: newton", "method: newton_krylov");
  // Bonds breaking at Newton's iterates (break_during_newton) reach the same crack here.
  std::ofstream(breaking) << replace(deck, "method: newton",
                                     "method: newton_krylov, break_during_newton: 1.0e-3");
  auto run = [&](const std::string& launcher, const fs::path& d, const std::string& name) {
    const std::string cmd = fmt::format("{} {} run {} -o {} -q --threads 1", launcher,
                                        PERIDOT_BINARY, d.string(), (out / name).string());
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return out / name;
  };
  const fs::path ref = run("", newton, "serial");
  const std::string mpi = fmt::format("{} -n", PERIDOT_MPIEXEC);
  const std::vector<fs::path> runs = {
      run(mpi + " 1", krylov, "np1"), run(mpi + " 2", newton, "np2"),
      run(mpi + " 3", krylov, "np3"), run(mpi + " 2", breaking, "np2_breaking"),
      run(mpi + " 3", breaking, "np3_breaking")};
  EXPECT_NE(read_text(runs[1] / "run.json").find("\"ranks\": 2"), std::string::npos);
  const auto fa = post::read_pvd(ref);
  const post::NumericCsv ha = post::read_numeric_csv(ref / "history.csv", "history");
  for (const fs::path& b : runs) {
    const auto fb = post::read_pvd(b);
    ASSERT_EQ(fa.size(), fb.size()) << b;
    for (std::size_t k = 0; k < fa.size(); ++k) {
      const post::Frame A = post::read_frame(fa[k].file), B = post::read_frame(fb[k].file);
      std::map<std::int64_t, std::size_t> at;
      const auto ida = A.integers("id"), idb = B.integers("id");
      ASSERT_EQ(ida.size(), idb.size());
      for (std::size_t i = 0; i < idb.size(); ++i) at[idb[i]] = i;
      const auto ua = A.doubles("displacement"), ub = B.doubles("displacement");
      const auto da = A.doubles("damage"), db = B.doubles("damage");
      double diff = 0, dmg = 0;
      for (std::size_t i = 0; i < ida.size(); ++i) {
        const std::size_t j = at.at(ida[i]);
        for (int c = 0; c < 3; ++c) diff = std::max(diff, std::abs(ua[3 * i + c] - ub[3 * j + c]));
        dmg = std::max(dmg, std::abs(da[i] - db[j]));
      }
      const double rel = diff / std::max(max_abs(ua), 1e-300);
      std::printf("%s frame %zu: max |du|/max |u| = %.3g, max |d damage| = %.3g\n",
                  b.filename().c_str(), k, rel, dmg);
      EXPECT_LT(rel, 1e-6) << b << " frame " << k;
      EXPECT_EQ(dmg, 0.0) << b << " frame " << k;
    }
    const post::NumericCsv hb = post::read_numeric_csv(b / "history.csv", "history");
    ASSERT_EQ(ha.rows.size(), hb.rows.size());
    // Reactions to within 1e-6 of the largest reaction (the solver's tolerance is 1e-9 of it).
    double scale = 0;
    for (std::size_t c = 0; c < ha.header.size(); ++c)
      if (ha.header[c].find("reaction") != std::string::npos)
        for (const auto& row : ha.rows) scale = std::max(scale, std::abs(row[c]));
    EXPECT_GT(scale, 0.0);
    for (std::size_t c = 0; c < ha.header.size(); ++c) {
      const std::string& name = ha.header[c];
      if (name != "broken_bonds" && name.find("reaction") == std::string::npos) continue;
      const auto cb = std::find(hb.header.begin(), hb.header.end(), name) - hb.header.begin();
      double diff = 0;
      for (std::size_t r = 0; r < ha.rows.size(); ++r)
        diff = std::max(diff, std::abs(ha.rows[r][c] - hb.rows[r][static_cast<std::size_t>(cb)]));
      if (name == "broken_bonds")
        EXPECT_EQ(diff, 0.0) << b;
      else
        EXPECT_LE(diff, 1e-6 * scale) << b << " " << name;
    }
  }
  // break_during_newton reached the distributed solver: the breaking runs broke their bonds at
  // Newton's iterates, with fewer break-and-re-solve passes (the history's break_passes) than
  // the reference, which breaks at equilibrium only (measured: 0 against 22).
  auto passes = [](const fs::path& d) {
    const post::NumericCsv h = post::read_numeric_csv(d / "history.csv", "history");
    const auto c = std::find(h.header.begin(), h.header.end(), "break_passes") - h.header.begin();
    EXPECT_LT(static_cast<std::size_t>(c), h.header.size()) << d;
    double sum = 0;
    for (const auto& row : h.rows)
      if (static_cast<std::size_t>(c) < row.size()) sum += row[static_cast<std::size_t>(c)];
    return sum;
  };
  const double ref_passes = passes(ref);
  EXPECT_GT(ref_passes, 2.0);
  EXPECT_LT(passes(runs[3]), ref_passes / 2) << runs[3];
  EXPECT_LT(passes(runs[4]), ref_passes / 2) << runs[4];
}

// max_break_passes caps the breaking at Newton's iterates by the same rule on one process
// (newton, LDLT) and on 2 and 3 ranks (newton_krylov): tests/mpi/newton_krylov.yaml with
// break_during_newton and max_break_passes 2 gives the same capped steps, the same Newton
// iterates that broke bonds (the progress lines' "(capped)" and "(+N in Newton)") and the same
// broken bonds after every step. Before the in-process PETSc tests (see above).
TEST(NewtonKrylov, CappedBreakingInNewtonOnOneTwoAndThreeRanks) {
  const fs::path out = fs::path(PERIDOT_TEST_OUT) / "newton_krylov_capped";
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string deck = read_text(fs::path(PERIDOT_SOURCE_DIR) / "tests/mpi/newton_krylov.yaml");
  const std::string cap = "break_during_newton: 1.0e-3, max_break_passes: 2";
  const fs::path newton = out / "newton.yaml", krylov = out / "newton_krylov.yaml";
  std::ofstream(newton) << replace(deck, "method: newton", "method: newton, " + cap);
  std::ofstream(krylov) << replace(deck, "method: newton", "method: newton_krylov, " + cap);
  // Per load step: "break passes P[ (capped)][ (+N in Newton)]" from the progress lines.
  auto run = [&](const std::string& launcher, const fs::path& d, const std::string& name) {
    const fs::path log = out / (name + ".log");
    const std::string cmd =
        fmt::format("{} {} run {} -o {} --threads 1 > {} 2>&1", launcher, PERIDOT_BINARY,
                    d.string(), (out / name).string(), log.string());
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<std::string> steps;
    std::istringstream lines(read_text(log));
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("load step ", 0) != 0) continue;
      const auto a = line.find("break passes "), b = line.find("  broken bonds");
      EXPECT_NE(a, std::string::npos) << line;
      EXPECT_NE(b, std::string::npos) << line;
      if (a != std::string::npos && b != std::string::npos) steps.push_back(line.substr(a, b - a));
    }
    const post::NumericCsv h = post::read_numeric_csv(out / name / "history.csv", "history");
    const auto c = static_cast<std::size_t>(
        std::find(h.header.begin(), h.header.end(), "broken_bonds") - h.header.begin());
    EXPECT_LT(c, h.header.size());
    std::vector<double> broken;
    for (const auto& row : h.rows)
      if (c < row.size()) broken.push_back(row[c]);
    return std::pair{steps, broken};
  };
  const auto ref = run("", newton, "serial");
  const std::string mpi = fmt::format("{} -n", PERIDOT_MPIEXEC);
  long capped = 0;
  for (const std::string& s : ref.first) {
    std::printf("serial: %s\n", s.c_str());
    capped += s.find("(capped)") != std::string::npos;
    // At most 2 passes: "break passes 0 (capped) (+2 in Newton)", "break passes 1 (+1 in ...".
    EXPECT_TRUE(s.find("(+3") == std::string::npos && s.find("passes 3") == std::string::npos) << s;
  }
  EXPECT_EQ(ref.first.size(), 4u);
  EXPECT_GT(capped, 0) << "the cap should stop the breaking in a step";
  for (const auto& [launcher, name] :
       {std::pair{mpi + " 2", std::string("np2")}, std::pair{mpi + " 3", std::string("np3")}}) {
    const auto got = run(launcher, krylov, name);
    EXPECT_EQ(got.first, ref.first) << name;
    EXPECT_EQ(got.second, ref.second) << name;
  }
}

TEST(NewtonKrylov, MatchesNewtonPmbGamg) {
  expect_same_equilibria(kPmb, "preconditioner: gamg");
}
TEST(NewtonKrylov, MatchesNewtonPmbBlockJacobi) {
  expect_same_equilibria(kPmb, "preconditioner: bjacobi");
}
TEST(NewtonKrylov, MatchesNewtonLpsGamg) {
  expect_same_equilibria(kLps, "preconditioner: gamg");
}
TEST(NewtonKrylov, MatchesNewtonLpsBlockJacobi) {
  expect_same_equilibria(kLps, "preconditioner: bjacobi");
}
TEST(NewtonKrylov, BreakingInNewtonGivesTheSameCrack) {
  expect_same_crack_breaking_in_newton(kLps, "newton_krylov");
}
// newton (LDLT) shares the iteration; PMB keeps its factorisations cheap.
TEST(NewtonKrylov, BreakingInNewtonGivesTheSameCrackLdlt) {
  expect_same_crack_breaking_in_newton(kPmb, "newton");
}
TEST(NewtonKrylov, BreakingInNewtonIsCapped) {
  expect_capped_in_newton(kLps, "newton_krylov");
}
TEST(NewtonKrylov, BreakingInNewtonIsCappedLdlt) {
  expect_capped_in_newton(kPmb, "newton");
}
// A Newton solve that broke bonds at its iterates and then failed (here it is given 2
// iterations since the last break) falls back to relaxation from its last iterate, with the
// bonds broken there still broken; the break passes at equilibrium follow, so that every step
// still ends in equilibrium with no intact bond past its critical stretch.
TEST(NewtonKrylov, FallbackAfterBreakingInNewton) {
  const std::string deck =
      replace(bar(kPmb, "method: newton, break_during_newton: 1.0e-3, max_iterations: 2"),
              "steps: 4", "steps: 3");
  const Solved s = solve(deck, 3, true);
  // Steps whose one solve (no break pass) broke bonds at Newton's iterates and fell back.
  long both = 0;
  for (std::size_t k = 0; k < s.reports.size(); ++k) {
    const LoadStepReport& r = s.reports[k];
    std::printf(
        "step %zu: %ld iterations, %ld fallbacks, %ld break passes + %ld in Newton, %zu broken: "
        "%s\n",
        k + 1, r.iterations, r.fallbacks, r.break_passes, r.newton_breaks, s.broken_after[k],
        r.message.c_str());
    EXPECT_FALSE(r.break_capped);
    EXPECT_LT(r.residual, 1e-9) << "step " << k + 1;
    EXPECT_EQ(s.past_after[k], 0u) << "step " << k + 1 << ": intact bonds past s0";
    both += r.break_passes == 0 && r.fallbacks > 0 && r.newton_breaks > 0;
  }
  EXPECT_GT(both, 0) << "a step should fall back after breaking bonds in Newton";
  EXPECT_GT(s.broken, 0u);
}

}  // namespace
}  // namespace peridot

// Open MPI keeps its allocations to the end of the process: LeakSanitizer is off in this binary,
// as ENVIRONMENT turns it off for the MPI tests (gtest_discover_tests passes one variable of a
// list on, so this binary sets its own).
#if defined(__SANITIZE_ADDRESS__)
#define PERIDOT_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PERIDOT_TEST_ASAN 1
#endif
#endif
#ifdef PERIDOT_TEST_ASAN
// (ASAN_OPTIONS, which CI sets with detect_leaks=1, would win over __asan_default_options.)
extern "C" __attribute__((used)) int __lsan_is_turned_off() {
  return 1;
}
#endif

int main(int argc, char** argv) {
  // One thread, as ctest gives the other tests (OpenMP read OMP_NUM_THREADS before main: spinning
  // threads on a shared core made these tests several times slower). The environment wins.
  if (!std::getenv("OMP_NUM_THREADS")) omp_set_num_threads(1);
  // For the runs under mpirun (SameAnswersOnOneTwoAndThreeRanks): as root in CI, three ranks on
  // fewer cores; one thread a rank. What the environment already says wins.
  for (const char* v :
       {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
        "OMPI_MCA_rmaps_base_oversubscribe=1", "OMP_NUM_THREADS=1", "OMP_WAIT_POLICY=passive"}) {
    const std::string s = v;
    const auto eq = s.find('=');
    setenv(s.substr(0, eq).c_str(), s.substr(eq + 1).c_str(), 0);
  }
  peridot::par::init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  peridot::par::finalize();
  return rc;
}
