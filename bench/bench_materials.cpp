// The inelastic models against LPS and PMB on the same bonds: one full force evaluation
// (Problem::compute_forces, every pass of the model) and the commit of its history, on the
// simple-cubic cube of bench_lps (horizon 3.015 dx, 22^3 nodes, small random displacements,
// failure on but never triggering). Issue 17's aims: elastic_plastic and viscoelastic cost at
// most 2x LPS per bond update. bench/materials.py runs this binary in rounds and takes the ratio
// to LPS within each round (the machine's speed drifts over minutes).
//
// Counters: bond_updates (directed bonds x evaluations / s), model_B_per_bond
// (Model::memory_bytes(), which includes the models' internal state, over the bonds),
// state_B_per_bond (the internal state alone), yielded (the fraction of bonds whose plastic
// state the evaluation changes: micro-plastic bonds, or bonds of yielding elastic_plastic nodes).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/problem/problem.hpp"

namespace {

constexpr double kDx = 1.0e-3;
constexpr double kDt = 1.0e-7;  // the history step the viscous models see (Model::history_dt)

// Deck material of each benchmarked case. The yield stresses put about half of the cube in the
// plastic regime at the benchmark's displacements: elastic_plastic 1.75e8 Pa (the bonds of
// about half of the nodes flow), micro-plastic bonds 1e8 Pa (about half of the bonds);
// `yielded` reports the fraction.
std::string material_of(const std::string& model) {
  const std::string elastic = "density: 8000, bulk_modulus: 1.6e11";
  const std::string shear = ", shear_modulus: 7.9e10";
  const std::string fail = ", failure: {critical_stretch: 1.0}";
  if (model == "pmb") return "{model: pmb, " + elastic + fail + "}";
  if (model == "lps") return "{model: lps, " + elastic + shear + fail + "}";
  if (model == "elastic_plastic")
    return "{model: elastic_plastic, " + elastic + shear + ", yield_stress: 1.75e8" + fail + "}";
  if (model == "viscoelastic")
    return "{model: viscoelastic, " + elastic + shear +
           ", relaxation_fraction: 0.5, relaxation_time: 1.0e-6" + fail + "}";
  if (model == "pmb_plastic")
    return "{model: pmb, " + elastic + ", yield_stress: 1.0e8" + fail + "}";
  if (model == "pmb_viscous")
    return "{model: pmb, " + elastic + ", damping_time: 1.0e-7" + fail + "}";
  std::abort();
}

std::unique_ptr<peridot::Problem> build(const std::string& model, int cells) {
  const double side = cells * kDx;
  const std::string deck = fmt::format(
      "discretization: {{spacing: {}, horizon_factor: 3.015}}\n"
      "blocks: [{{name: cube, material: m, shape: {{box: {{min: [0, 0, 0], max: [{s}, {s}, "
      "{s}]}}}}}}]\n"
      "materials: {{m: {}}}\n"
      "solver: {{final_time: 1.0}}\n",
      kDx, material_of(model), fmt::arg("s", side));
  auto prob = peridot::build_problem(peridot::config::parse_deck(deck, "<bench>", "."));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> du(-1.0e-3 * kDx, 1.0e-3 * kDx);
  for (double& u : prob->model.u) u = du(rng);
  prob->model.history_dt = kDt;
  prob->model.step_dt = kDt;
  return prob;
}

peridot::Problem& cached(const std::string& model, int cells) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<peridot::Problem>> cache;
  auto& slot = cache[{model, cells}];
  if (!slot) slot = build(model, cells);
  return *slot;
}

// The fraction of bonds whose plastic state one evaluation from the committed state changes.
double yielded_fraction(peridot::Problem& p) {
  peridot::MaterialState& st = p.model.state;
  for (std::size_t a = 0; a < st.size(); ++a) {
    peridot::StateArray& arr = st[a];
    if (arr.field.name != "plastic_stretch" && arr.field.name != "plastic_extension") continue;
    std::size_t changed = 0;
    for (std::size_t k = 0; k < arr.now.size(); ++k) changed += arr.next[k] != arr.now[k];
    return arr.now.empty() ? 0.0 : static_cast<double>(changed) / arr.now.size();
  }
  return 0.0;
}

void bm_forces(benchmark::State& state, std::string model, int cells, int threads) {
  peridot::Problem& p = cached(model, cells);
  omp_set_num_threads(threads);
  for (auto _ : state) {
    p.compute_forces(false, nullptr);
    // The solver commits once per step: the history read next time is the state written now.
    // Committing here would let the plastic and viscous states drift over the iterations, so
    // the benchmark swaps twice (the cost of the step's swap, and the same state every time).
    p.model.state.commit();
    p.model.state.commit();
    benchmark::ClobberMemory();
  }
  if (peridot::count_broken(p.model) != 0) state.SkipWithError("bonds broke");
  const double bonds = static_cast<double>(p.model.num_bonds());
  const double updates = bonds * static_cast<double>(state.iterations());
  state.counters["bonds"] = bonds;
  state.counters["bond_updates"] = benchmark::Counter(updates, benchmark::Counter::kIsRate);
  state.counters["per_thread"] = benchmark::Counter(updates / threads, benchmark::Counter::kIsRate);
  state.counters["model_B_per_bond"] = static_cast<double>(p.model.memory_bytes()) / bonds;
  state.counters["state_B_per_bond"] = static_cast<double>(p.model.state.memory_bytes()) / bonds;
  state.counters["yielded"] = yielded_fraction(p);
}

}  // namespace

int main(int argc, char** argv) {
  // 22^3 nodes: 1.11e6 bonds; BENCH_MATERIALS_CELLS sets another edge.
  const char* env = std::getenv("BENCH_MATERIALS_CELLS");
  const int cells = env ? std::atoi(env) : 22;
  const std::string size = env ? fmt::format("cells{}", cells) : "1M";
  for (const char* model :
       {"pmb", "lps", "elastic_plastic", "viscoelastic", "pmb_plastic", "pmb_viscous"})
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(fmt::format("{}/{}/threads:{}", model, size, threads).c_str(),
                                   bm_forces, std::string(model), cells, threads)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
