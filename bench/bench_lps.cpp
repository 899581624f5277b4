// LPS against PMB on the same bonds: one full force evaluation (Problem::compute_forces: PMB's
// single pass; LPS's dilatation pass then force pass) on a simple-cubic block with horizon
// 3.015 dx, small random displacements, failure on but never triggering. The aim: an
// LPS step costs at most 2x a PMB step on the same bonds; the ratio is lps/pmb of the times.
// The correspondence model (three passes; linear_elastic and j2_plastic, Silling's control) on
// the same bonds: issue 17's aim is at most 3x the LPS cost.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>
#include <cstdlib>

#include <map>
#include <memory>
#include <random>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/problem/problem.hpp"

namespace {

std::unique_ptr<peridot::Problem> build(const std::string& model, int cells) {
  const double dx = 1.0e-3, side = cells * dx;
  const std::string moduli = "density: 8000, bulk_modulus: 1.6e11";
  const std::string material =
      model == "lps"
          ? "{model: lps, " + moduli + ", shear_modulus: 7.9e10, failure: {critical_stretch: 1.0}}"
      : model == "correspondence" ? "{model: correspondence, " + moduli +
                                        ", shear_modulus: 7.9e10, failure: {critical_stretch: 1.0}}"
      : model == "correspondence_j2"
          ? "{model: correspondence, " + moduli +
                ", shear_modulus: 7.9e10, classical: {model: j2_plastic, yield_stress: 4.0e8}, "
                "failure: {critical_stretch: 1.0}}"
          : "{model: pmb, " + moduli + ", failure: {critical_stretch: 1.0}}";
  const std::string deck = fmt::format(
      "discretization: {{spacing: {}, horizon_factor: 3.015}}\n"
      "blocks: [{{name: cube, material: m, shape: {{box: {{min: [0, 0, 0], max: [{s}, {s}, "
      "{s}]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "solver: {{final_time: 1.0}}\n",
      dx, material, fmt::arg("s", side));
  auto prob = peridot::build_problem(peridot::config::parse_deck(deck, "<bench>", "."));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> du(-1.0e-3 * dx, 1.0e-3 * dx);
  for (double& u : prob->model.u) u = du(rng);
  return prob;
}

peridot::Problem& cached(const std::string& model, int cells) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<peridot::Problem>> cache;
  auto& slot = cache[{model, cells}];
  if (!slot) slot = build(model, cells);
  return *slot;
}

void bm_forces(benchmark::State& state, std::string model, int cells, int threads) {
  peridot::Problem& p = cached(model, cells);
  omp_set_num_threads(threads);
  for (auto _ : state) {
    p.compute_forces(false, nullptr);
    benchmark::ClobberMemory();
  }
  if (peridot::count_broken(p.model) != 0) state.SkipWithError("bonds broke");
  const double bonds = static_cast<double>(p.model.num_bonds());
  const double updates = bonds * static_cast<double>(state.iterations());
  state.counters["bonds"] = bonds;
  state.counters["bond_updates"] = benchmark::Counter(updates, benchmark::Counter::kIsRate);
  state.counters["per_thread"] = benchmark::Counter(updates / threads, benchmark::Counter::kIsRate);
  state.counters["model_B_per_bond"] = static_cast<double>(p.model.memory_bytes()) / bonds;
}

}  // namespace

int main(int argc, char** argv) {
  // 22^3 nodes: 1.11e6 bonds; BENCH_LPS_CELLS=56 (2.0e7 bonds) sets another edge.
  const char* env = std::getenv("BENCH_LPS_CELLS");
  const int cells = env ? std::atoi(env) : 22;
  const std::string size = env ? fmt::format("cells{}", cells) : "1M";
  for (const char* model : {"pmb", "lps", "correspondence", "correspondence_j2"})
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(
          fmt::format("{}_forces/{}/threads:{}", model, size, threads).c_str(), bm_forces,
          std::string(model), cells, threads)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
