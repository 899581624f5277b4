// Every registered material model through the one interface (Peridynamics.jl's
// test_material_interface in spirit): each model has an example here and in the distributed
// deck tests/mpi/materials.yaml, rejects an unknown key, closes its energy balance without
// failure (dissipation counted), and gives bitwise the same fields, histories and state on 1 and
// 2 threads, in 3D and 2D, with bonds breaking, and the same forces and history whether an
// evaluation computes energy or not. (Ranks: Mpi.SameAnswers.materials.)
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../support.hpp"
#include "peridot/config/config.hpp"
#include "peridot/solver/explicit.hpp"

using namespace peridot;

namespace {

// A valid parameter set of every model (more than one where a model has variants).
struct Example {
  const char* model;
  const char* name;
  const char* keys;  // besides model and density
};
const Example kExamples[] = {
    {"pmb", "pmb", "youngs_modulus: 70.0e9"},
    {"pmb", "pmb micro-plastic", "youngs_modulus: 70.0e9, yield_stress: 6.0e7"},
    {"pmb", "pmb visco-micro-elastic", "youngs_modulus: 70.0e9, damping_time: 2.0e-8"},
    {"lps", "lps", "youngs_modulus: 70.0e9, poissons_ratio: 0.3"},
    {"elastic_plastic", "elastic_plastic",
     "youngs_modulus: 70.0e9, poissons_ratio: 0.3, yield_stress: 6.0e7, hardening_modulus: "
     "1.0e9"},
    {"viscoelastic", "viscoelastic",
     "youngs_modulus: 70.0e9, poissons_ratio: 0.3, relaxation_fraction: 0.5, relaxation_time: "
     "2.0e-6"},
    {"correspondence", "correspondence", "youngs_modulus: 70.0e9, poissons_ratio: 0.3"},
    {"correspondence", "correspondence j2_plastic",
     "youngs_modulus: 70.0e9, poissons_ratio: 0.3, classical: {model: j2_plastic, yield_stress: "
     "6.0e7, hardening_modulus: 1.0e9}"},
};

std::string material(const Example& e, const std::string& more = "") {
  return fmt::format("{{model: {}, density: 2700, {}{}}}", e.model, e.keys, more);
}

// The free plate of Lps.EnergyConservation, 4 times faster (the plastic examples yield).
std::string plate(const Example& e, int dimension, const std::string& more = "") {
  return test::free_plate_deck(material(e, more), 4, dimension);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST(MaterialInterface, EveryModelHasAnExampleAndIsInTheMpiDeck) {
  std::ifstream in(std::string(PERIDOT_SOURCE_DIR) + "/tests/mpi/materials.yaml");
  std::stringstream deck;
  deck << in.rdbuf();
  for (const std::string& model : material_models()) {
    bool found = false;
    for (const Example& e : kExamples) found |= model == e.model;
    EXPECT_TRUE(found) << "no example of model " << model << " in this test";
    EXPECT_NE(deck.str().find("model: " + model + ","), std::string::npos)
        << "tests/mpi/materials.yaml has no block of model " << model;
  }
}

TEST(MaterialInterface, EveryModelRejectsAnUnknownKey) {
  for (const Example& e : kExamples) {
    try {
      config::parse_deck(plate(e, 3, ", bogus_parameter: 1"), "test.yaml", ".");
      ADD_FAILURE() << e.name << " accepted an unknown key";
    } catch (const InputError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find("materials.m.bogus_parameter"), std::string::npos) << what;
      EXPECT_NE(what.find("unknown key"), std::string::npos) << what;
    }
  }
}

TEST(MaterialInterface, EveryModelClosesItsEnergyBalanceWithoutFailure) {
  for (const Example& e : kExamples)
    for (int dim : {3, 2}) {
      const auto b = test::explicit_energy_balance(plate(e, dim), 120, 5);
      std::printf("%-24s %dD: energy balance within %.2e of the initial energy; dissipated %.3f\n",
                  e.name, dim, b.worst / b.initial, b.dissipated / b.initial);
      EXPECT_EQ(b.broken, 0u) << e.name;
      // Energy is exchanged: stored, or dissipated by the plastic and viscous models.
      EXPECT_GT(b.peak_strain + b.dissipated, 0.05 * b.initial) << e.name;
      EXPECT_LT(b.worst, 1e-3 * b.initial) << e.name << " " << dim << "D";
    }
}

TEST(MaterialInterface, EveryModelGivesTheSameBitsOnOneAndTwoThreads) {
  for (const Example& e : kExamples)
    for (int dim : {3, 2}) {
      // Bonds break (critical stretch 1e-3) and a pre-crack cuts some.
      const std::string deck =
          plate(e, dim, ", failure: {critical_stretch: 1.0e-3}") +
          "precracks: [{rectangle: {corner: [0.012, 0.004, -1], edge1: [0.006, 0, 0], edge2: "
          "[0, 0, 3]}}]\n";
      const std::vector<Model> runs = test::explicit_runs_on_threads(deck, {1, 2}, 40);
      const Model &a = runs[0], &b = runs[1];
      const std::string what = fmt::format("{} {}D", e.name, dim);
      EXPECT_GT(count_broken(a), a.precracked_bonds) << what << ": no bond broke";
      EXPECT_TRUE(same_bits(a.u, b.u)) << what;
      EXPECT_TRUE(same_bits(a.v, b.v)) << what;
      EXPECT_TRUE(same_bits(a.f, b.f)) << what;
      EXPECT_TRUE(same_bits(a.intact, b.intact)) << what;
      EXPECT_TRUE(same_bits(a.strain_energy_density, b.strain_energy_density)) << what;
      EXPECT_TRUE(same_bits(a.dissipated, b.dissipated)) << what;
      ASSERT_EQ(a.state.size(), b.state.size());
      for (std::size_t k = 0; k < a.state.size(); ++k)
        EXPECT_TRUE(same_bits(a.state[k].now, b.state[k].now))
            << what << " " << a.state[k].field.name;
    }
}

// The force pass of a model may take a faster loop where no energy is asked for (the
// vectorised common case of elastic_plastic, viscoelastic and the inelastic PMB bonds): from
// the same committed state, an evaluation with energy and one without give the same forces
// and the same next history, bit for bit, in 3D and 2D, with bonds broken.
TEST(MaterialInterface, EveryModelGivesTheSameBitsWithAndWithoutEnergy) {
  for (const Example& e : kExamples)
    for (int dim : {3, 2}) {
      auto prob = test::problem_from_yaml(plate(e, dim, ", failure: {critical_stretch: 1.0e-3}"));
      ExplicitSolver solver = test::explicit_solver(*prob);
      solver.initialize(false);
      for (int s = 1; s <= 30; ++s) solver.step(false);
      Model& m = prob->model;
      const std::string what = fmt::format("{} {}D", e.name, dim);
      ASSERT_GT(count_broken(m), 0u) << what << ": no bond broke";
      prob->compute_forces(true, nullptr);
      const std::vector<double> f_energy = m.f;
      std::vector<std::vector<double>> next_energy;
      for (std::size_t k = 0; k < m.state.size(); ++k) next_energy.push_back(m.state[k].next);
      prob->compute_forces(false, nullptr);
      EXPECT_TRUE(same_bits(f_energy, m.f)) << what;
      for (std::size_t k = 0; k < m.state.size(); ++k) {
        if (m.state[k].field.kind != StateField::Kind::History) continue;
        EXPECT_TRUE(same_bits(next_energy[k], m.state[k].next))
            << what << " " << m.state[k].field.name;
      }
    }
}
