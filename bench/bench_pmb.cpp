// PMB throughput: the real kernel (peridot::pmb_forces), the general one with bond weights and
// the Silling-Askari criterion (pmb_forces_general, vector and scalar path) and a full explicit
// step (ExplicitSolver::step) on a simple-cubic block, horizon 3.015 dx (122 bonds per bulk node),
// built through the library's own path (config::parse_deck + build_problem: fill_lattice,
// Morton order, find_families). Displacements are small and random (stretch ~1e-3, nonzero);
// failure is on (critical stretch 1) but never triggers.
//
// Counters: bond_updates (directed bonds x iterations / wall time), per_thread (the same over
// the OpenMP thread count), model_B_per_bond (Model::memory_bytes() / bonds), peak_rss_B_per_bond
// (the process's peak resident set size, VmHWM, over bonds, from just before the model is built
// (where the kernel allows the reset) to the end of the benchmark) and build_rss_B_per_bond (peak
// RSS over the build less the RSS before it).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/material/pmb.hpp"
#include "peridot/problem/problem.hpp"
#include "peridot/solver/explicit.hpp"

namespace {

// kB field of /proc/self/status ("VmHWM", "VmRSS"), in bytes; 0 when unknown.
std::size_t status_bytes(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, len, field) == 0 && line.size() > len && line[len] == ':')
      return std::stoull(line.substr(len + 1)) * 1024;
  return 0;
}

// Resets VmHWM to the current RSS (Linux >= 4.0); harmless where unsupported.
void reset_peak_rss() {
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

struct Case {
  int cells = 0;  // nodes per edge of the cube
  std::unique_ptr<peridot::Problem> prob;
  double peak_rss = 0, build_rss = 0;
};

// One model alive at a time (the previous one is freed first), so that the peak RSS is this
// model's.
Case& model_with(int cells) {
  static Case c;
  if (c.cells == cells) return c;
  c.prob.reset();
  c.cells = 0;
  const double dx = 1.0e-3, side = cells * dx;
  const std::string deck = fmt::format(
      "discretization: {{spacing: {dx}, horizon_factor: 3.015}}\n"
      "blocks:\n"
      "  - {{name: cube, material: steel, shape: {{box: {{min: [0, 0, 0], max: [{s}, {s}, "
      "{s}]}}}}}}\n"
      "materials:\n"
      "  steel: {{model: pmb, density: 8000, youngs_modulus: 191.0e9,\n"
      "           failure: {{critical_stretch: 1.0}}}}\n"
      "solver: {{type: explicit, final_time: 1.0, safety_factor: 0.8}}\n",
      fmt::arg("dx", dx), fmt::arg("s", side));
  const std::size_t rss_before = status_bytes("VmRSS");
  reset_peak_rss();
  const peridot::config::Config cfg = peridot::config::parse_deck(deck, "<bench>", ".");
  c.prob = peridot::build_problem(cfg);
  peridot::Model& m = c.prob->model;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> du(-1.0e-3 * dx, 1.0e-3 * dx);
  for (double& u : m.u) u = du(rng);
  const double bonds = static_cast<double>(m.num_bonds());
  c.peak_rss = static_cast<double>(status_bytes("VmHWM")) / bonds;
  c.build_rss =
      (static_cast<double>(status_bytes("VmHWM")) - static_cast<double>(rss_before)) / bonds;
  c.cells = cells;
  return c;
}

void report(benchmark::State& state, const Case& c, int threads) {
  const peridot::Model& m = c.prob->model;
  const double bonds = static_cast<double>(m.num_bonds());
  const double updates = bonds * static_cast<double>(state.iterations());
  state.counters["bonds"] = bonds;
  state.counters["bond_updates"] = benchmark::Counter(updates, benchmark::Counter::kIsRate);
  state.counters["per_thread"] = benchmark::Counter(updates / threads, benchmark::Counter::kIsRate);
  state.counters["model_B_per_bond"] = static_cast<double>(m.memory_bytes()) / bonds;
  // The peak since the model's build: the build and every run on it (the kernels' scratch).
  state.counters["peak_rss_B_per_bond"] =
      std::max(c.peak_rss, static_cast<double>(status_bytes("VmHWM")) / bonds);
  state.counters["build_rss_B_per_bond"] = c.build_rss;
}

// The material kernel alone: one pmb_forces pass over every node.
void bm_pmb_forces(benchmark::State& state, int cells, int threads, bool energy) {
  Case& c = model_with(cells);
  omp_set_num_threads(threads);
  peridot::Model& m = c.prob->model;
  const peridot::Material& mat = *c.prob->materials.front();
  const double cm = mat.micromodulus(), s0 = mat.critical_stretch();
  peridot::PmbRows rows;  // the kernels' scratch, kept between calls as PmbMaterial keeps it
  for (auto _ : state) {
    peridot::pmb_forces(m, 0, m.num_nodes, cm, s0, nullptr, energy, &rows);
    benchmark::DoNotOptimize(m.f.data());
    benchmark::ClobberMemory();
  }
  if (peridot::count_broken(m) != 0) state.SkipWithError("bonds broke");
  report(state, c, threads);
}

// The general kernel in the case of the LAMMPS comparison (bench/lammps): bond weights (the
// linear edge ramp (delta + dx/2 - |xi|)/dx beyond delta - dx/2), Silling-Askari with alpha =
// 0.25 and force_on_breaking_step; its vector path (AVX-512 builds) or its scalar one.
void bm_pmb_general(benchmark::State& state, int cells, int threads, bool vector) {
  Case& c = model_with(cells);
  omp_set_num_threads(threads);
  peridot::Model& m = c.prob->model;
  const peridot::Material& mat = *c.prob->materials.front();
  const double cm = mat.micromodulus(), s0 = mat.critical_stretch();
  const double dx = 1.0e-3, delta = 3.015 * dx;
  m.bond_scale.resize(m.num_bonds());
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t j = m.families.neighbor[k];
      const double r = std::hypot(m.x[3 * j] - m.x[3 * i], m.x[3 * j + 1] - m.x[3 * i + 1],
                                  m.x[3 * j + 2] - m.x[3 * i + 2]);
      m.bond_scale[k] = static_cast<float>(std::min(1.0, (delta + 0.5 * dx - r) / dx));
    }
  std::vector<double> prev(m.num_nodes, s0), next(m.num_nodes);
  peridot::PmbRows rows;
  for (auto _ : state) {
    const peridot::SillingAskari sa{s0, 0.25, 0, prev.data(), next.data(), true, prev.size()};
    if (vector)
      peridot::pmb_forces_general(m, 0, m.num_nodes, cm, s0, 0.0, nullptr, false, {}, &sa, &rows);
    else
      peridot::pmb_forces_general_scalar(m, 0, m.num_nodes, cm, s0, 0.0, nullptr, false, {}, &sa);
    prev.swap(next);
    benchmark::DoNotOptimize(m.f.data());
    benchmark::ClobberMemory();
  }
  if (peridot::count_broken(m) != 0) state.SkipWithError("bonds broke");
  report(state, c, threads);
  std::vector<float>().swap(m.bond_scale);  // leave the model as found for the next benchmark
}

// A full velocity-Verlet step (kick, drift, forces, kick) through ExplicitSolver.
void bm_explicit_step(benchmark::State& state, int cells, int threads, bool energy) {
  Case& c = model_with(cells);
  omp_set_num_threads(threads);
  peridot::Problem& p = *c.prob;
  peridot::Model& m = p.model;
  const std::vector<double> u0 = m.u, v0 = m.v;
  peridot::ExplicitSolver solver(
      m, p.loads, [&](bool e, const std::vector<double>* b) { p.compute_forces(e, b); },
      p.time_step);
  solver.initialize(energy);
  for (auto _ : state) {
    solver.step(energy);
    benchmark::ClobberMemory();
  }
  if (peridot::count_broken(m) != 0) state.SkipWithError("bonds broke");
  m.u = u0;  // leave the state as found for the next benchmark
  m.v = v0;
  report(state, c, threads);
}

}  // namespace

int main(int argc, char** argv) {
  struct Size {
    const char* name;
    int cells;
  };
  // 22^3 nodes: 1.11e6 bonds; 56^3 nodes: 2.01e7 bonds. BENCH_PMB_CELLS="10,47" replaces them
  // by cubes of those edges, named cells<N> (bench/limits/scaling.sh).
  std::vector<Size> sizes = {{"1M", 22}, {"20M", 56}};
  std::vector<std::string> names;
  if (const char* env = std::getenv("BENCH_PMB_CELLS")) {
    sizes.clear();
    std::string list = env;
    for (std::size_t at = 0; at < list.size();) {
      const std::size_t comma = std::min(list.find(',', at), list.size());
      names.push_back("cells" + list.substr(at, comma - at));
      at = comma + 1;
    }
    for (const std::string& n : names) sizes.push_back({n.c_str(), std::stoi(n.substr(5))});
  }
  for (const Size& s : sizes)
    for (int threads : {1, 2}) {
      const int cells = s.cells;
      const std::string tail = fmt::format("{}/threads:{}", s.name, threads);
      benchmark::RegisterBenchmark(("pmb_forces/" + tail).c_str(), bm_pmb_forces, cells, threads,
                                   false)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("pmb_forces_energy/" + tail).c_str(), bm_pmb_forces, cells,
                                   threads, true)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("pmb_general/" + tail).c_str(), bm_pmb_general, cells, threads,
                                   true)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("pmb_general_scalar/" + tail).c_str(), bm_pmb_general, cells,
                                   threads, false)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("explicit_step/" + tail).c_str(), bm_explicit_step, cells,
                                   threads, false)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
