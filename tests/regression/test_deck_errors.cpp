// The real binary on bad decks: exit status 2, one message "FILE:LINE:COL: error: 'key': ..."
// that names the file, the line, the key and what was expected, no crash, and nothing computed
// (no output folder). Also the command line itself: check, --version, --help, bad arguments.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "binary.hpp"
#include "peridot/version.hpp"

namespace {

namespace fs = std::filesystem;

using peridot::test::regex_escape;
using peridot::test::Result;
using peridot::test::run_peridot;
using peridot::test::slurp;

// 1-based line of the first occurrence of needle in text (0 and a failure when absent).
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << needle << "' is not in the deck";
    return 0;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Replaces the one occurrence of what in text.
std::string replaced(std::string text, const std::string& what, const std::string& with) {
  const auto at = text.find(what);
  if (at == std::string::npos || text.find(what, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << what << "' does not occur exactly once in the deck";
    return text;
  }
  return text.replace(at, what.size(), with);
}

// A good deck of 200 nodes; each key on its own line so that lines can be checked. The bad
// decks below are edits of it.
const std::string kGood = R"(title: tiny plate
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {critical_stretch: 0.01}
node_sets:
  left: {block: plate, box: {min: [0, 0, 0], max: [0.001, 0.01, 0.002]}}
initial_conditions:
  - node_set: left
    velocity: [1, 0, 0]
boundary_conditions:
  - node_set: left
    velocity: {x: "1"}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-deck
  fields: {every: 5}
  history: {every: 1}
)";

class DeckErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("peridot-deck-errors-") + std::to_string(getpid()) + "-" +
            info->test_suite_name() + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Writes a file into the test's folder; returns its absolute path.
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // peridot run DECK -o <dir>/out-cli
  Result run_deck(const std::string& deck) {
    return run_peridot({"run", deck, "-o", (dir_ / "out-cli").string()}, dir_);
  }

  // Nothing was computed: neither the -o folder nor the deck's output.directory exists.
  void expect_nothing_written() const {
    EXPECT_FALSE(fs::exists(dir_ / "out-cli")) << "an output folder was created";
    EXPECT_FALSE(fs::exists(dir_ / "out-deck")) << "an output folder was created";
  }

  // Exit status 2 and one clean message on stderr that starts with `where` (a regular
  // expression) and contains every one of `says`.
  static void expect_bad_input(const Result& r, const std::string& where,
                               std::initializer_list<std::string> says) {
    EXPECT_FALSE(r.signaled) << "killed by a signal; stderr:\n" << r.err;
    EXPECT_EQ(r.status, 2) << "stderr:\n" << r.err;
    for (const char* crash : {"terminate called", "what()", "Aborted", "core dumped",
                              "Segmentation", "peridot: error:"})
      EXPECT_EQ(r.err.find(crash), std::string::npos) << "stderr:\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
        << "expected one line on stderr, got:\n"
        << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("^" + where)))
        << "stderr does not start with /" << where << "/:\n"
        << r.err;
    for (const auto& s : says)
      EXPECT_NE(r.err.find(s), std::string::npos) << "stderr lacks '" << s << "':\n" << r.err;
  }

  // "FILE:LINE:COL: error: 'KEY': "
  static std::string at(const std::string& file, int line, const std::string& key) {
    return regex_escape(file) + ":" + std::to_string(line) + ":[0-9]+: error: '" +
           regex_escape(key) + "': ";
  }

  // The edited deck gives exit status 2 with the message at `line` naming `key`, for `run`
  // (which then writes nothing) and for `check`.
  void expect_deck_error(const std::string& deck_text, int line, const std::string& key,
                         std::initializer_list<std::string> says) {
    const std::string deck = write("deck.yaml", deck_text);
    {
      SCOPED_TRACE("peridot run");
      expect_bad_input(run_deck(deck), at(deck, line, key), says);
      expect_nothing_written();
    }
    {
      SCOPED_TRACE("peridot check");
      expect_bad_input(run_peridot({"check", deck}, dir_), at(deck, line, key), says);
    }
  }

  fs::path dir_;
};

// --- the deck file itself -------------------------------------------------------------------

TEST_F(DeckErrors, MissingDeckFile) {
  const std::string deck = (dir_ / "no-such-deck.yaml").string();
  expect_bad_input(run_deck(deck), regex_escape(deck) + ": error: ", {"no such file"});
  expect_nothing_written();
}

TEST_F(DeckErrors, DeckIsAFolder) {
  fs::create_directories(dir_ / "folder.yaml");
  const std::string deck = (dir_ / "folder.yaml").string();
  expect_bad_input(run_deck(deck), regex_escape(deck) + ": error: ", {"folder"});
  expect_nothing_written();
}

TEST_F(DeckErrors, EmptyDeck) {
  const std::string deck = write("deck.yaml", "# nothing but a comment\n");
  expect_bad_input(run_deck(deck), regex_escape(deck) + ": error: ", {"empty"});
  expect_nothing_written();
}

// --- malformed YAML -------------------------------------------------------------------------

TEST_F(DeckErrors, UnclosedBracketNamesItsLine) {
  // The parser notices on the next line; the message points at the bracket left open.
  const std::string text = replaced(kGood, "spacing: 1.0e-3", "spacing: [1.0e-3");
  const std::string deck = write("deck.yaml", text);
  const int line = line_of(text, "spacing: [");
  expect_bad_input(run_deck(deck), regex_escape(deck) + ":" + std::to_string(line) + ":12: error: ",
                   {"malformed YAML", "'['", "never closed"});
  expect_nothing_written();
}

TEST_F(DeckErrors, UnclosedBraceNamesItsLine) {
  const std::string text = replaced(kGood, "velocity: {x: \"1\"}", "velocity: {x: \"1\"");
  const std::string deck = write("deck.yaml", text);
  const int line = line_of(text, "velocity: {x");
  expect_bad_input(run_deck(deck), regex_escape(deck) + ":" + std::to_string(line) + ":15: error: ",
                   {"malformed YAML", "'{'", "never closed"});
  expect_nothing_written();
}

TEST_F(DeckErrors, MismatchedBracketNamesItsLine) {
  const std::string text =
      replaced(kGood, "max: [0.01, 0.01, 0.002]}}", "max: [0.01, 0.01, 0.002}}");
  const std::string deck = write("deck.yaml", text);
  const int line = line_of(text, "0.002}}");
  expect_bad_input(run_deck(deck), regex_escape(deck) + ":" + std::to_string(line) + ":[0-9]+: ",
                   {"malformed YAML"});
  expect_nothing_written();
}

// --- unknown keys ---------------------------------------------------------------------------

TEST_F(DeckErrors, UnknownTopLevelKey) {
  const std::string text = replaced(kGood, "materials:", "materails:");
  expect_deck_error(text, line_of(text, "materails:"), "materails",
                    {"unknown key", "did you mean 'materials'", "expected one of:", "solver"});
}

TEST_F(DeckErrors, UnknownNestedKey) {
  const std::string text = replaced(kGood, "density: 8000", "densty: 8000");
  expect_deck_error(text, line_of(text, "densty"), "materials.steel.densty",
                    {"unknown key", "did you mean 'density'", "expected one of:"});
}

TEST_F(DeckErrors, UnknownKeyInShape) {
  const std::string text = replaced(kGood, "max: [0.01, 0.01, 0.002]", "maks: [0.01, 0.01, 0.002]");
  expect_deck_error(text, line_of(text, "maks"), "blocks[0].shape.box.maks",
                    {"unknown key", "did you mean 'max'"});
}

// --- wrong types and values -----------------------------------------------------------------

TEST_F(DeckErrors, StringWhereANumberIsExpected) {
  const std::string text = replaced(kGood, "density: 8000", "density: \"abc\"");
  expect_deck_error(text, line_of(text, "density:"), "materials.steel.density",
                    {"expected a number", "'abc'"});
}

TEST_F(DeckErrors, ListWhereANumberIsExpected) {
  const std::string text = replaced(kGood, "spacing: 1.0e-3", "spacing: [1, 2]");
  expect_deck_error(text, line_of(text, "spacing:"), "discretization.spacing",
                    {"expected a number", "a list"});
}

TEST_F(DeckErrors, FractionWhereAnIntegerIsExpected) {
  const std::string text = replaced(kGood, "steps: 5", "steps: 2.5");
  expect_deck_error(text, line_of(text, "steps:"), "solver.steps",
                    {"expected an integer", "'2.5'"});
}

TEST_F(DeckErrors, NumberWhereAMapIsExpected) {
  const std::string text = replaced(kGood, "fields: {every: 5}", "fields: 5");
  expect_deck_error(text, line_of(text, "fields:"), "output.fields", {"expected a map"});
}

TEST_F(DeckErrors, NegativeModulus) {
  const std::string text = replaced(kGood, "youngs_modulus: 191.0e9", "youngs_modulus: -191.0e9");
  expect_deck_error(text, line_of(text, "youngs_modulus:"), "materials.steel.youngs_modulus",
                    {"expected a positive number"});
}

TEST_F(DeckErrors, TwoModuliForPmb) {
  const std::string text =
      replaced(kGood, "youngs_modulus: 191.0e9", "youngs_modulus: 191.0e9\n    bulk_modulus: 1e11");
  expect_deck_error(text, line_of(text, "model: pmb"), "materials.steel",
                    {"bulk_modulus", "youngs_modulus", "not both"});
}

// The correspondence model's keys: a classical model that does not exist, j2_plastic without its
// yield stress, and (once the geometry exists) a block too thin for a shape tensor.
const char* kCorrespondence = R"(    model: correspondence
    density: 8000
    youngs_modulus: 191.0e9
    poissons_ratio: 0.3
    classical: {model: CLASSICAL}
)";

std::string correspondence_deck(const std::string& classical) {
  std::string c = kCorrespondence;
  c.replace(c.find("CLASSICAL"), 9, classical);
  return replaced(kGood,
                  "    model: pmb\n    density: 8000\n    youngs_modulus: 191.0e9\n    failure: "
                  "{critical_stretch: 0.01}\n",
                  c);
}

TEST_F(DeckErrors, CorrespondenceUnknownClassicalModel) {
  const std::string text = correspondence_deck("j2_plastik");
  expect_deck_error(text, line_of(text, "classical:"), "materials.steel.classical.model",
                    {"expected one of 'linear_elastic', 'j2_plastic', 'drucker_prager'",
                     "'j2_plastik'", "did you mean 'j2_plastic'"});
}

TEST_F(DeckErrors, CorrespondenceJ2WithoutYieldStress) {
  const std::string text = correspondence_deck("j2_plastic, hardening_modulus: 1.0e9");
  // A missing key is reported at the map that lacks it.
  expect_deck_error(text, line_of(text, "classical:"), "materials.steel.classical.yield_stress",
                    {"required key is missing", "j2_plastic needs yield_stress"});
}

TEST_F(DeckErrors, CorrespondenceYieldStressForLinearElastic) {
  const std::string text = correspondence_deck("linear_elastic, yield_stress: 4.0e8");
  expect_deck_error(text, line_of(text, "classical:"), "materials.steel.classical.yield_stress",
                    {"applies to classical model j2_plastic"});
}

TEST_F(DeckErrors, CorrespondencePeridigmControlWithoutCoefficient) {
  const std::string text =
      replaced(correspondence_deck("linear_elastic"), "    classical: {model: linear_elastic}\n",
               "    zero_energy_control: {form: peridigm}\n");
  expect_deck_error(text, line_of(text, "zero_energy_control:"),
                    "materials.steel.zero_energy_control.coefficient",
                    {"required key is missing", "form peridigm needs coefficient"});
}

TEST_F(DeckErrors, CorrespondenceBlockTooThinForAShapeTensor) {
  // One layer of nodes (z extent one spacing): every shape tensor is singular.
  const std::string text = replaced(correspondence_deck("linear_elastic"),
                                    "max: [0.01, 0.01, 0.002]", "max: [0.01, 0.01, 0.001]");
  expect_deck_error(
      text, line_of(text, "- name: plate"), "blocks.plate",
      {"too thin for model correspondence", "100 of its nodes", "three independent directions"});
}

TEST_F(DeckErrors, SafetyFactorAboveOne) {
  const std::string text = replaced(kGood, "steps: 5", "steps: 5\n  safety_factor: 1.5");
  expect_deck_error(text, line_of(text, "safety_factor:"), "solver.safety_factor",
                    {"expected a value in (0, 1]"});
}

// --- missing keys ---------------------------------------------------------------------------

TEST_F(DeckErrors, MissingSolver) {
  std::string text = kGood;
  text.erase(text.find("solver:"), text.find("output:") - text.find("solver:"));
  // A missing key is reported at the map that lacks it: here the whole deck, line 1.
  expect_deck_error(text, 1, "solver", {"required key is missing", "expected a map"});
}

TEST_F(DeckErrors, MissingSpacing) {
  const std::string text = replaced(kGood, "  spacing: 1.0e-3\n", "");
  // Reported at the discretization map, which starts at its first key.
  expect_deck_error(text, line_of(text, "horizon_factor"), "discretization.spacing",
                    {"required key is missing", "expected a positive number"});
}

TEST_F(DeckErrors, SolverWithoutDuration) {
  const std::string text = replaced(kGood, "  steps: 5\n", "");
  expect_deck_error(text, line_of(text, "type: explicit"), "solver",
                    {"final_time", "time_step and steps"});
}

// --- errors that show once the geometry exists ----------------------------------------------

TEST_F(DeckErrors, EmptyBlockHasNoNodes) {
  // A hollow cylinder thinner than the spacing: its one candidate lattice point, on the axis,
  // lies in the hole.
  const std::string text = replaced(kGood, "materials:\n", R"(  - name: pin
    material: steel
    shape:
      cylinder: {base: [0.02, 0, 0], axis: [0, 0, 1], radius: 4.0e-4, inner_radius: 2.0e-4, length: 5.0e-4}
materials:
)");
  expect_deck_error(text, line_of(text, "name: pin"), "blocks.pin", {"no nodes", "spacing"});
}

TEST_F(DeckErrors, NodeSetSelectsNothing) {
  const std::string text = replaced(
      kGood, "initial_conditions:", R"(  far: {block: plate, box: {min: [1, 1, 1], max: [2, 2, 2]}}
initial_conditions:)");
  expect_deck_error(text, line_of(text, "far:"), "node_sets.far", {"selects no node"});
}

// --- expressions ----------------------------------------------------------------------------

TEST_F(DeckErrors, ExpressionDoesNotParse) {
  const std::string text = replaced(kGood, "velocity: {x: \"1\"}", "velocity: {x: \"16*(\"}");
  expect_deck_error(text, line_of(text, "16*("), "boundary_conditions[0].velocity.x",
                    {"'16*('", "does not parse", "variables: x, y, z, t"});
}

TEST_F(DeckErrors, ExpressionWithUnknownVariable) {
  const std::string text = replaced(kGood, "velocity: {x: \"1\"}", "velocity: {x: \"16*q\"}");
  expect_deck_error(text, line_of(text, "16*q"), "boundary_conditions[0].velocity.x",
                    {"'16*q'", "does not parse", "\"q\"", "variables: x, y, z, t"});
}

TEST_F(DeckErrors, InitialConditionExpressionDoesNotParse) {
  const std::string text = replaced(kGood, "velocity: [1, 0, 0]", "velocity: [1, \"2*\", 0]");
  expect_deck_error(text, line_of(text, "2*"), "initial_conditions[0].velocity",
                    {"'2*'", "does not parse"});
}

TEST_F(DeckErrors, ExpressionListOfWrongLength) {
  const std::string text = replaced(kGood, "velocity: [1, 0, 0]", "velocity: [1, 0]");
  expect_deck_error(text, line_of(text, "velocity: [1, 0]"), "initial_conditions[0].velocity",
                    {"expected a list of 3 expressions"});
}

// --- names ----------------------------------------------------------------------------------

TEST_F(DeckErrors, UnknownMaterialName) {
  const std::string text = replaced(kGood, "material: steel", "material: stel");
  expect_deck_error(text, line_of(text, "material: stel"), "blocks[0].material",
                    {"no material named 'stel'", "did you mean 'steel'"});
}

TEST_F(DeckErrors, UnknownNodeSetName) {
  const std::string text =
      replaced(kGood, "  - node_set: left\n    velocity: {", "  - node_set: lft\n    velocity: {");
  expect_deck_error(text, line_of(text, "node_set: lft"), "boundary_conditions[0].node_set",
                    {"no node set named 'lft'", "did you mean 'left'"});
}

TEST_F(DeckErrors, UnknownBlockNameInNodeSet) {
  const std::string text = replaced(kGood, "{block: plate,", "{block: plat,");
  expect_deck_error(text, line_of(text, "plat,"), "node_sets.left.block",
                    {"no block named 'plat'", "did you mean 'plate'"});
}

// --- fracture: failure criterion, no-fail regions, interfaces ------------------------------

TEST_F(DeckErrors, UnknownFailureCriterion) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}",
                                    "failure: {fracture_energy: 2.0e4, criterion: energie}");
  expect_deck_error(text, line_of(text, "criterion: energie"), "materials.steel.failure.criterion",
                    {"expected 'stretch' or 'energy'", "did you mean 'energy'"});
}

TEST_F(DeckErrors, EnergyCriterionNeedsFractureEnergy) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}",
                                    "failure: {critical_stretch: 0.01, criterion: energy}");
  expect_deck_error(text, line_of(text, "criterion: energy"), "materials.steel.failure.criterion",
                    {"give fracture_energy"});
}

TEST_F(DeckErrors, SillingAskariAlphaMustNotBeNegative) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}",
                                    "failure: {critical_stretch: 0.01, alpha: -0.25}");
  expect_deck_error(text, line_of(text, "alpha: -0.25"), "materials.steel.failure.alpha",
                    {"expected alpha >= 0", "-0.25"});
}

// The good deck with its steel as an LPS material with the given failure map.
std::string lps_with_failure(const std::string& failure) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}", failure);
  return replaced(text, "model: pmb\n    density: 8000\n    youngs_modulus: 191.0e9",
                  "model: lps\n    density: 8000\n    youngs_modulus: 191.0e9\n"
                  "    poissons_ratio: 0.3");
}

TEST_F(DeckErrors, SillingAskariAlphaIsForPmbOnly) {
  const std::string text = lps_with_failure("failure: {critical_stretch: 0.01, alpha: 0.25}");
  expect_deck_error(text, line_of(text, "alpha: 0.25"), "materials.steel.failure.alpha",
                    {"model 'pmb' only", "'lps'"});
}

TEST_F(DeckErrors, SillingAskariAlphaNeedsTheStretchCriterion) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}",
                                    "failure: {fracture_energy: 2.0e4, criterion: energy, "
                                    "alpha: 0.25}");
  expect_deck_error(text, line_of(text, "alpha: 0.25"), "materials.steel.failure.alpha",
                    {"stretch criterion"});
}

TEST_F(DeckErrors, ForceOnBreakingStepIsABool) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}",
                                    "failure: {critical_stretch: 0.01, force_on_breaking_step: 2}");
  expect_deck_error(text, line_of(text, "force_on_breaking_step: 2"),
                    "materials.steel.failure.force_on_breaking_step", {"expected true or false"});
}

TEST_F(DeckErrors, ForceOnBreakingStepIsForPmbOnly) {
  const std::string text =
      lps_with_failure("failure: {critical_stretch: 0.01, force_on_breaking_step: true}");
  expect_deck_error(text, line_of(text, "force_on_breaking_step: true"),
                    "materials.steel.failure.force_on_breaking_step",
                    {"model 'pmb' only", "'lps'"});
}

// --- material models beyond linear elasticity ----------------------------------------------

// kGood with the material's model and moduli replaced (failure kept).
std::string with_model(const std::string& model_lines) {
  return replaced(kGood, "model: pmb\n    density: 8000\n    youngs_modulus: 191.0e9", model_lines);
}

TEST_F(DeckErrors, ElasticPlasticNeedsAYieldStress) {
  const std::string text = with_model(
      "model: elastic_plastic\n    density: 8000\n    youngs_modulus: 191.0e9\n"
      "    poissons_ratio: 0.3");
  expect_deck_error(text, line_of(text, "model: elastic_plastic"), "materials.steel.yield_stress",
                    {"required key is missing", "positive number"});
}

TEST_F(DeckErrors, ElasticPlasticHardeningMustNotBeNegative) {
  const std::string text = with_model(
      "model: elastic_plastic\n    density: 8000\n    youngs_modulus: 191.0e9\n"
      "    poissons_ratio: 0.3\n    yield_stress: 4.0e8\n    hardening_modulus: -1.0e9");
  expect_deck_error(text, line_of(text, "hardening_modulus:"), "materials.steel.hardening_modulus",
                    {"expected hardening_modulus >= 0", "-1000000000"});
}

TEST_F(DeckErrors, RelaxationFractionOutsideZeroOne) {
  const std::string text = with_model(
      "model: viscoelastic\n    density: 8000\n    youngs_modulus: 191.0e9\n"
      "    poissons_ratio: 0.3\n    relaxation_fraction: 1.5\n    relaxation_time: 1.0e-6");
  expect_deck_error(text, line_of(text, "relaxation_fraction:"),
                    "materials.steel.relaxation_fraction", {"expected a value in [0, 1]", "1.5"});
}

TEST_F(DeckErrors, RelaxationTimeMustBePositive) {
  const std::string text = with_model(
      "model: viscoelastic\n    density: 8000\n    youngs_modulus: 191.0e9\n"
      "    poissons_ratio: 0.3\n    relaxation_fraction: 0.5\n    relaxation_time: 0");
  expect_deck_error(text, line_of(text, "relaxation_time:"), "materials.steel.relaxation_time",
                    {"expected a positive number", "0"});
}

TEST_F(DeckErrors, DampingTimeIsForPmbOnly) {
  const std::string text = with_model(
      "model: lps\n    density: 8000\n    youngs_modulus: 191.0e9\n"
      "    poissons_ratio: 0.3\n    damping_time: 1.0e-7");
  expect_deck_error(text, line_of(text, "damping_time:"), "materials.steel.damping_time",
                    {"'damping_time' is implemented for model 'pmb' only, not 'lps'"});
}

TEST_F(DeckErrors, MicroPlasticBondsTakeTheStretchCriterion) {
  const std::string text =
      replaced(replaced(kGood, "failure: {critical_stretch: 0.01}",
                        "failure: {fracture_energy: 2.0e4, criterion: energy}"),
               "youngs_modulus: 191.0e9", "youngs_modulus: 191.0e9\n    yield_stress: 1.0e9");
  expect_deck_error(text, line_of(text, "yield_stress:"), "materials.steel.yield_stress",
                    {"stretch criterion", "criterion: energy"});
}

TEST_F(DeckErrors, NewtonNeedsATangent) {
  std::string text =
      replaced(with_model("model: elastic_plastic\n    density: 8000\n    youngs_modulus: 191.0e9\n"
                          "    poissons_ratio: 0.3\n    yield_stress: 4.0e8"),
               "solver:\n  type: explicit\n  time_step: 1.0e-8\n  steps: 5",
               "solver:\n  type: quasi_static\n  method: newton\n  final_time: 1\n  steps: 5");
  text = replaced(replaced(text, "velocity: {x: \"1\"}", "displacement: {x: \"1.0e-6 * t\"}"),
                  "initial_conditions:\n  - node_set: left\n    velocity: [1, 0, 0]\n", "");
  expect_deck_error(text, line_of(text, "method: newton"), "solver.method",
                    {"method: newton needs the tangent", "block 'plate'", "elastic_plastic",
                     "method: relaxation"});
}

TEST_F(DeckErrors, LpsFailureTakesNoEnergyCriterion) {
  const std::string text = lps_with_failure("failure: {fracture_energy: 2.0e4, criterion: energy}");
  expect_deck_error(text, line_of(text, "criterion: energy"), "materials.steel.failure.criterion",
                    {"criterion 'energy' is implemented for model 'pmb' only, not 'lps'"});
}

TEST_F(DeckErrors, StressCriterionIsForLpsOnly) {
  const std::string text = replaced(kGood, "failure: {critical_stretch: 0.01}",
                                    "failure: {critical_stretch: 0.01, criterion: stress}");
  expect_deck_error(text, line_of(text, "criterion: stress"), "materials.steel.failure.criterion",
                    {"criterion 'stress' is implemented for model 'lps' only, not 'pmb'"});
}

TEST_F(DeckErrors, LpsStressCriterionNeedsAFailureValue) {
  const std::string text = lps_with_failure("failure: {criterion: stress}");
  expect_deck_error(text, line_of(text, "criterion: stress"), "materials.steel.failure",
                    {"give exactly one of critical_stretch or fracture_energy"});
}

TEST_F(DeckErrors, NoFailNamesAnUnknownNodeSet) {
  const std::string text =
      replaced(kGood, "initial_conditions:\n", "no_fail: [lef]\ninitial_conditions:\n");
  expect_deck_error(text, line_of(text, "no_fail: [lef]"), "no_fail[0]",
                    {"no node set named 'lef'", "did you mean 'left'"});
}

TEST_F(DeckErrors, InterfaceNeedsTwoBlocks) {
  const std::string text = replaced(kGood, "initial_conditions:\n",
                                    "interfaces:\n  - {blocks: [plate], bonded: false}\n"
                                    "initial_conditions:\n");
  expect_deck_error(text, line_of(text, "blocks: [plate]"), "interfaces[0].blocks",
                    {"expected a list of two block names"});
}

TEST_F(DeckErrors, InterfaceOfABlockWithItself) {
  const std::string text = replaced(kGood, "initial_conditions:\n",
                                    "interfaces:\n  - {blocks: [plate, plate], critical_stretch: "
                                    "0.001}\ninitial_conditions:\n");
  expect_deck_error(text, line_of(text, "blocks: [plate, plate]"), "interfaces[0].blocks",
                    {"two different blocks"});
}

TEST_F(DeckErrors, InterfaceNamesAnUnknownBlock) {
  const std::string text =
      replaced(kGood, "initial_conditions:\n",
               "interfaces:\n  - {blocks: [plate, plat], bonded: false}\ninitial_conditions:\n");
  expect_deck_error(text, line_of(text, "blocks: [plate, plat]"), "interfaces[0].blocks",
                    {"no block named 'plat'", "did you mean 'plate'"});
}

TEST_F(DeckErrors, UnbondedInterfaceWithACriticalStretch) {
  const std::string text =
      replaced(kGood, "initial_conditions:\n",
               "interfaces:\n  - blocks: [plate, plate2]\n    bonded: false\n    "
               "critical_stretch: 0.001\ninitial_conditions:\n");
  const std::string two = replaced(
      text, "materials:\n",
      "  - name: plate2\n    material: steel\n    shape: {box: {min: [0.01, 0, 0], max: [0.02, "
      "0.01, 0.002]}}\nmaterials:\n");
  expect_deck_error(two, line_of(two, "critical_stretch: 0.001"), "interfaces[0].critical_stretch",
                    {"unbonded interface has no bonds"});
}

// --- node files -----------------------------------------------------------------------------

const std::string kShapeLine = "shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}";

TEST_F(DeckErrors, MissingNodeFile) {
  const std::string text = replaced(kGood, kShapeLine, "nodes: {file: missing-nodes.txt}");
  expect_deck_error(text, line_of(text, "missing-nodes.txt"), "blocks[0].nodes.file",
                    {"missing-nodes.txt", "does not exist"});
}

TEST_F(DeckErrors, MalformedNodeFileLineIsNamed) {
  write("nodes.txt",
        "# x y z block volume\n"
        "0 0 0 1 1e-9\n"
        "0.001 0 0 1 1e-9\n"
        "0 0.001 oops 1 1e-9\n");
  const std::string text = replaced(kGood, kShapeLine, "nodes: {file: nodes.txt}");
  const std::string deck = write("deck.yaml", text);
  const std::string nodes = (dir_ / "nodes.txt").string();
  // The line and the column of the token that does not parse, and why.
  expect_bad_input(
      run_deck(deck), regex_escape(nodes) + ":4:9: error: ",
      {"expected 5 columns 'x y z block volume'", "column 3 (z): 'oops' is not a number"});
  expect_nothing_written();
}

TEST_F(DeckErrors, NodeFileLineThatIsNotNumbersIsAnError) {
  // A line whose first field is not a number is not a comment: only '#' starts one.
  write("nodes.txt",
        "x y z block volume\n"
        "0 0 0 1 1e-9\n");
  const std::string text = replaced(kGood, kShapeLine, "nodes: {file: nodes.txt}");
  const std::string deck = write("deck.yaml", text);
  expect_bad_input(run_deck(deck), regex_escape((dir_ / "nodes.txt").string()) + ":1:1: error: ",
                   {"expected 5 columns", "a header line must start with '#'"});
  expect_nothing_written();
}

TEST_F(DeckErrors, NodeFileWithoutNodesOfTheBlock) {
  write("nodes.txt", "0 0 0 1 1e-9\n0.001 0 0 1 1e-9\n");
  const std::string text = replaced(kGood, kShapeLine, "nodes: {file: nodes.txt, block_id: 7}");
  expect_deck_error(text, line_of(text, "name: plate"), "blocks.plate", {"no nodes"});
}

// --- the command line -----------------------------------------------------------------------

using DeckCommandLine = DeckErrors;

TEST_F(DeckCommandLine, CheckGoodDeckPrintsTheModel) {
  const std::string deck = write("deck.yaml", kGood);
  const Result r = run_peridot({"check", deck}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  const std::string all = r.out + r.err;
  for (const char* s : {"nodes 200", "bonds ", "stable time step", "time step 1e-08 s", "steps 5",
                        "node set left: 20 nodes", "deck OK"})
    EXPECT_NE(all.find(s), std::string::npos) << "'" << s << "' missing from:\n" << all;
  expect_nothing_written();
}

TEST_F(DeckCommandLine, CheckNodeFileDeck) {
  write("nodes.txt",
        "# x y z block volume\n"
        "0 0 0 1 1e-9   # first\n"
        "\n"
        "0.001 0 0 1 1e-9\n"
        "0.002 0 0 2 1e-9\n");
  std::string text = replaced(kGood, kShapeLine, "nodes: {file: nodes.txt, block_id: 1}");
  text = replaced(text, "max: [0.001, 0.01, 0.002]", "max: [0.0005, 0.01, 0.002]");
  const Result r = run_peridot({"check", write("deck.yaml", text)}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE((r.out + r.err).find("nodes 2,"), std::string::npos) << r.out << r.err;
}

TEST_F(DeckCommandLine, RunGoodDeckWritesItsOutputs) {
  const std::string deck = write("deck.yaml", kGood);
  const Result r =
      run_peridot({"run", deck, "-o", (dir_ / "out-cli").string(), "-q", "-t", "1"}, dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "") << "-q prints nothing";
  const fs::path out = dir_ / "out-cli";
  EXPECT_FALSE(fs::exists(dir_ / "out-deck")) << "-o overrides output.directory";
  for (const char* f : {"fields.pvd", "fields/step_00000000.vtu", "fields/step_00000005.vtu",
                        "history.csv", "run.json", "log.txt"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string history = slurp(out / "history.csv");
  EXPECT_EQ(
      history.rfind("step,time,kinetic_energy,strain_energy,dissipated_energy,external_work,"
                    "broken_bonds,left_force_x,left_force_y,left_force_z,left_disp_x,left_disp_y,"
                    "left_disp_z,plate_com_position_x,plate_com_position_y,plate_com_position_z,"
                    "plate_com_velocity_x,plate_com_velocity_y,plate_com_velocity_z,"
                    "plate_com_acceleration_x,plate_com_acceleration_y,plate_com_acceleration_z\n",
                    0),
      0u)
      << history;
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 7) << "header + steps 0..5";
  EXPECT_NE(slurp(out / "run.json").find("\"status\": \"complete\""), std::string::npos);
  const std::string vtu = slurp(out / "fields/step_00000005.vtu");
  for (const char* name : {"displacement", "velocity", "force_density", "damage",
                           "strain_energy_density", "volume", "block", "id"})
    EXPECT_NE(vtu.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  EXPECT_NE(slurp(out / "log.txt").find("resolved deck"), std::string::npos);
}

TEST_F(DeckCommandLine, UnwritableOutputFolderIsARuntimeFailure) {
  const std::string deck = write("deck.yaml", kGood);
  write("a-file", "");
  const Result r = run_peridot({"run", deck, "-q", "-o", (dir_ / "a-file" / "out").string()}, dir_);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("peridot: error: cannot create output folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
}

TEST_F(DeckCommandLine, Version) {
  const Result r = run_peridot({"--version"}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE((r.out + r.err).find(std::string("peridot ") + peridot::kVersion), std::string::npos)
      << r.out << r.err;
}

TEST_F(DeckCommandLine, Help) {
  const std::vector<std::vector<std::string>> helps = {
      {"--help"}, {"-h"}, {"run", "--help"}, {"check", "--help"}};
  for (const auto& args : helps) {
    const Result r = run_peridot(args, dir_);
    EXPECT_EQ(r.status, 0) << args[0] << "\n" << r.err;
    EXPECT_NE((r.out + r.err).find("Usage"), std::string::npos) << r.out << r.err;
  }
  const Result r = run_peridot({"--help"}, dir_);
  for (const char* s : {"run", "check", "--version"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing from:\n" << r.out;
}

TEST_F(DeckCommandLine, UnknownSubcommand) {
  const Result r = run_peridot({"frobnicate", "deck.yaml"}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(r.err.empty());
}

TEST_F(DeckCommandLine, NoSubcommand) {
  const Result r = run_peridot({}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("subcommand"), std::string::npos) << r.err;
}

TEST_F(DeckCommandLine, UnknownFlag) {
  const std::string deck = write("deck.yaml", kGood);
  const Result r =
      run_peridot({"run", deck, "--frobnicate", "-o", (dir_ / "out-cli").string()}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  expect_nothing_written();
}

TEST_F(DeckCommandLine, BadThreadCount) {
  const std::string deck = write("deck.yaml", kGood);
  const Result r = run_peridot({"run", deck, "-t", "0", "-o", (dir_ / "out-cli").string()}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  expect_nothing_written();
}

TEST_F(DeckCommandLine, MissingDeckArgument) {
  const Result r = run_peridot({"run"}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("deck"), std::string::npos) << r.err;
}

}  // namespace

// --- contact, walls, indenters, rigid blocks ---------------------------------------------------

namespace {
const std::string kTwoBlocks = replaced(kGood, "materials:\n", R"(  - name: ball
    material: steel
    shape: {sphere: {center: [0.005, 0.005, 0.01], radius: 0.002}}
materials:
)");
}  // namespace

// With several blocks, history.csv has a broken-bond count per block, and the counts add up to
// broken_bonds in every row (each directed bond is owned by one node).
TEST_F(DeckCommandLine, PerBlockBrokenBondColumnsAddUpToTheTotal) {
  // The left edge pulls away (at -1 m/s) from a plate of tiny critical stretch: bonds break.
  std::string text = replaced(kTwoBlocks, "failure: {critical_stretch: 0.01}",
                              "failure: {critical_stretch: 1.0e-6}");
  text = replaced(text, "velocity: [1, 0, 0]", "velocity: [-1, 0, 0]");
  text = replaced(text, "velocity: {x: \"1\"}", "velocity: {x: \"-1\"}");
  const std::string deck = write("deck.yaml", text);
  const Result r = run_peridot({"run", deck, "-o", (dir_ / "out").string(), "-q"}, dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(slurp(dir_ / "out" / "history.csv"));
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) v.push_back(x);
    return v;
  };
  const auto header = split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name << " in: " << line;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t total = column("broken_bonds"), plate = column("plate_broken_bonds"),
                    ball = column("ball_broken_bonds");
  double last = 0;
  while (std::getline(in, line)) {
    const auto row = split(line);
    ASSERT_GT(row.size(), std::max({total, plate, ball}));
    EXPECT_EQ(std::stod(row[plate]) + std::stod(row[ball]), std::stod(row[total])) << line;
    last = std::stod(row[plate]);
  }
  EXPECT_GT(last, 0) << "no bond broke in the plate";
}

TEST_F(DeckErrors, ContactUnknownKey) {
  const std::string text =
      replaced(kTwoBlocks, "solver:", "contact: {radius: 1.0e-3, spring_constnat: 1.0e9}\nsolver:");
  expect_deck_error(text, line_of(text, "contact:"), "contact.spring_constnat",
                    {"unknown key", "did you mean 'spring_constant'"});
}

TEST_F(DeckErrors, ContactSearchRadiusBelowContactRadius) {
  const std::string text =
      replaced(kTwoBlocks, "solver:",
               "contact: {radius: 1.0e-3, spring_constant: 1.0e9, search_radius: 5.0e-4}\nsolver:");
  expect_deck_error(text, line_of(text, "contact:"), "contact.search_radius",
                    {"larger than the contact radius"});
}

TEST_F(DeckErrors, ContactUnknownForm) {
  const std::string text = replaced(
      kTwoBlocks,
      "solver:", "contact: {form: peridgm, radius: 1.0e-3, spring_constant: 1.0e9}\nsolver:");
  expect_deck_error(text, line_of(text, "contact:"), "contact.form",
                    {"expected 'peridigm' or 'pmb'", "did you mean 'peridigm'"});
}

TEST_F(DeckErrors, ContactPairNamesUnknownBlock) {
  const std::string text = replaced(
      kTwoBlocks, "solver:",
      "contact:\n  radius: 1.0e-3\n  spring_constant: 1.0e9\n  pairs: [[plate, bal]]\nsolver:");
  expect_deck_error(text, line_of(text, "pairs:"), "contact.pairs",
                    {"no block named 'bal'", "did you mean 'ball'"});
}

TEST_F(DeckErrors, ContactPairIsNotAPair) {
  const std::string text =
      replaced(kTwoBlocks, "solver:",
               "contact:\n  radius: 1.0e-3\n  spring_constant: 1.0e9\n  pairs: [[plate]]\nsolver:");
  expect_deck_error(text, line_of(text, "pairs:"), "contact.pairs", {"expected two block names"});
}

TEST_F(DeckErrors, WallWithZeroNormal) {
  const std::string text = replaced(
      kTwoBlocks, "solver:",
      "walls:\n  - {name: floor, point: [0, 0, 0], normal: [0, 0, 0], stiffness: 1.0e15}\nsolver:");
  expect_deck_error(text, line_of(text, "name: floor"), "walls[0].normal", {"zero vector"});
}

TEST_F(DeckErrors, WallPositionDependsOnSpace) {
  const std::string text = replaced(
      kTwoBlocks, "solver:",
      "walls:\n  - {name: floor, point: [0, 0, \"x\"], normal: [0, 0, 1], stiffness: 1.0e15}\n"
      "solver:");
  expect_deck_error(text, line_of(text, "name: floor"), "walls[0].point", {"depends on t only"});
}

TEST_F(DeckErrors, IndenterMissingRadius) {
  const std::string text = replaced(
      kTwoBlocks, "solver:",
      "indenters:\n  - {name: tip, center: [0, 0, \"0.01 - t\"], stiffness: 1.0e15}\nsolver:");
  expect_deck_error(text, line_of(text, "name: tip"), "indenters[0].radius", {"required"});
}

TEST_F(DeckErrors, IndenterNameClashesWithNodeSet) {
  const std::string text = replaced(kTwoBlocks, "solver:",
                                    "indenters:\n  - {name: left, center: [0, 0, 1], radius: "
                                    "1.0e-3, stiffness: 1.0e15}\nsolver:");
  expect_deck_error(text, line_of(text, "name: left"), "indenters[0].name", {"already used"});
}

TEST_F(DeckErrors, RigidIsNotABool) {
  const std::string text = replaced(kTwoBlocks, "    material: steel\n    shape: {sphere",
                                    "    material: steel\n    rigid: maybe\n    shape: {sphere");
  expect_deck_error(text, line_of(text, "rigid: maybe"), "blocks[1].rigid", {"true or false"});
}

TEST_F(DeckErrors, RigidBlockWithPrescribedVelocity) {
  std::string text = replaced(kGood, "    material: steel\n    shape: {box",
                              "    material: steel\n    rigid: true\n    shape: {box");
  expect_deck_error(text, line_of(text, "velocity: {x:"), "boundary_conditions[0].velocity",
                    {"rigid", "prescribed velocity"});
}

// `peridot post cracks`: bad folders and options are input errors (exit 2) that say what was
// expected.
TEST_F(DeckCommandLine, PostCracksErrors) {
  Result r = run_peridot({"post", "cracks", (dir_ / "no-such-run").string()}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-run' does not exist: expected the output folder"),
            std::string::npos)
      << r.err;
  fs::create_directories(dir_ / "run");
  r = run_peridot({"post", "cracks", (dir_ / "run").string()}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("fields.pvd' does not exist"), std::string::npos) << r.err;
  std::ofstream(dir_ / "run" / "fields.pvd")
      << "<VTKFile type=\"Collection\"><Collection>\n"
         "<DataSet timestep=\"0\" file=\"fields/step_0.vtu\"/></Collection></VTKFile>\n";
  r = run_peridot({"post", "cracks", (dir_ / "run").string()}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot open '" + (dir_ / "run" / "fields/step_0.vtu").string()),
            std::string::npos)
      << r.err;
  r = run_peridot({"post", "cracks", (dir_ / "run").string(), "--frames", "3"}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--frames '3': frame 3 does not exist"), std::string::npos) << r.err;
  r = run_peridot({"post", "cracks", (dir_ / "run").string(), "--seed", "1,x"}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--seed '1,x': 'x' is not a number"), std::string::npos) << r.err;
  r = run_peridot({"post"}, dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  r = run_peridot({"post", "cracks", "--help"}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* s : {"--threshold", "--direction", "--seed", "--frames", "--output"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing from:\n" << r.out;
}

TEST_F(DeckErrors, RigidBlockBondedToAnotherBlock) {
  const std::string text = replaced(kGood, "materials:\n", R"(  - name: ball
    material: steel
    rigid: true
    shape: {sphere: {center: [0.005, 0.005, 0.0035], radius: 0.002}}
materials:
)");
  expect_deck_error(text, line_of(text, "name: ball"), "blocks.ball",
                    {"rigid block 'ball' is bonded to block 'plate'"});
}

// --- quasi-static solver settings -----------------------------------------------------------

namespace {
// The good deck as a quasi-static run: the left edge held, the right edge pulled over 3 load
// steps.
std::string quasi_static_deck(const std::string& solver_extra = "") {
  std::string t = kGood;
  t = replaced(t, "initial_conditions:\n  - node_set: left\n    velocity: [1, 0, 0]\n", "");
  t = replaced(t, "node_sets:\n",
               "node_sets:\n  right: {block: plate, box: {min: [0.009, 0, 0], max: "
               "[0.01, 0.01, 0.002]}}\n");
  t = replaced(t, "  - node_set: left\n    velocity: {x: \"1\"}\n",
               "  - node_set: left\n    displacement: [0, 0, 0]\n"
               "  - node_set: right\n    displacement: {x: \"2.0e-5 * t\"}\n");
  t = replaced(t, "  type: explicit\n  time_step: 1.0e-8\n  steps: 5\n",
               "  type: quasi_static\n  steps: 3\n" + solver_extra);
  return t;
}
}  // namespace

TEST_F(DeckErrors, QuasiStaticZeroSteps) {
  const std::string text = replaced(quasi_static_deck(), "steps: 3", "steps: 0");
  expect_deck_error(text, line_of(text, "steps:"), "solver.steps",
                    {"expected an integer >= 1", "got 0"});
}

TEST_F(DeckErrors, QuasiStaticWithoutSteps) {
  const std::string text = replaced(quasi_static_deck(), "  steps: 3\n", "");
  expect_deck_error(text, line_of(text, "type: quasi_static"), "solver.steps",
                    {"required key is missing", "number of load steps"});
}

TEST_F(DeckErrors, QuasiStaticWithoutPrescribedDisplacement) {
  std::string text = quasi_static_deck();
  text = replaced(text, "    displacement: [0, 0, 0]\n", "    body_force: [0, 0, 0]\n");
  text =
      replaced(text, "    displacement: {x: \"2.0e-5 * t\"}\n", "    body_force: {x: \"1e6\"}\n");
  expect_deck_error(text, line_of(text, "type: quasi_static"), "solver",
                    {"at least one prescribed displacement", "rigid body"});
}

TEST_F(DeckErrors, QuasiStaticWithVelocityCondition) {
  const std::string text =
      replaced(quasi_static_deck(), "    displacement: [0, 0, 0]\n", "    velocity: [0, 0, 0]\n");
  expect_deck_error(text, line_of(text, "velocity: [0, 0, 0]"), "boundary_conditions[0].velocity",
                    {"prescribes displacements, not velocities"});
}

TEST_F(DeckErrors, QuasiStaticTakesNoTimeStep) {
  const std::string text = quasi_static_deck("  time_step: 1.0e-6\n");
  expect_deck_error(text, line_of(text, "time_step:"), "solver.time_step", {"no time step"});
}

TEST_F(DeckErrors, QuasiStaticUnknownMethod) {
  const std::string text = quasi_static_deck("  method: newtn\n");
  expect_deck_error(
      text, line_of(text, "method:"), "solver.method",
      {"expected 'relaxation', 'newton' or 'newton_krylov'", "did you mean 'newton'"});
}

// newton_krylov runs on PETSc: a build without it refuses the method at its key (exit 2); a
// build with it takes the deck.
TEST_F(DeckErrors, QuasiStaticNewtonKrylovNeedsPetsc) {
  const std::string text = quasi_static_deck("  method: newton_krylov\n");
#ifdef PERIDOT_HAVE_PETSC
  const auto r = run_peridot({"check", write("deck.yaml", text)}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
#else
  expect_deck_error(text, line_of(text, "method:"), "solver.method",
                    {"newton_krylov needs a build with PETSc"});
#endif
}

TEST_F(DeckErrors, QuasiStaticBreakDuringRelaxation) {
  std::string text = quasi_static_deck("  break_during_relaxation: 2\n");
  expect_deck_error(text, line_of(text, "break_during_relaxation:"),
                    "solver.break_during_relaxation", {"expected a relative residual < 1, got 2"});
  text = quasi_static_deck("  method: newton\n  break_during_relaxation: 1.0e-4\n");
  expect_deck_error(text, line_of(text, "break_during_relaxation:"),
                    "solver.break_during_relaxation", {"applies to method relaxation only"});
}

TEST_F(DeckErrors, QuasiStaticBreakDuringNewton) {
  std::string text = quasi_static_deck("  method: newton\n  break_during_newton: 2\n");
  expect_deck_error(text, line_of(text, "break_during_newton:"), "solver.break_during_newton",
                    {"expected a relative residual < 1, got 2"});
  text = quasi_static_deck("  method: newton\n  break_during_newton: -1.0e-3\n");
  expect_deck_error(text, line_of(text, "break_during_newton:"), "solver.break_during_newton",
                    {"expected"});
  text = quasi_static_deck("  break_during_newton: 1.0e-3\n");
  expect_deck_error(text, line_of(text, "break_during_newton:"), "solver.break_during_newton",
                    {"applies to methods newton and newton_krylov only"});
}

TEST_F(DeckErrors, QuasiStaticKeyOnExplicitSolver) {
  const std::string text = replaced(kGood, "steps: 5", "steps: 5\n  method: newton");
  expect_deck_error(text, line_of(text, "method:"), "solver.method",
                    {"applies to solver type quasi_static only"});
}

TEST_F(DeckCommandLine, QuasiStaticRunWritesConvergenceAndReactions) {
  const std::string deck = write("deck.yaml", quasi_static_deck());
  const Result r = run_peridot({"run", deck, "-o", (dir_ / "out").string(), "-q"}, dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string history = slurp(dir_ / "out" / "history.csv");
  EXPECT_EQ(history.rfind("step,time,strain_energy,dissipated_energy,external_work,broken_bonds,"
                          "iterations,residual,converged,break_passes,right_force_x",
                          0),
            0u)
      << history;
  EXPECT_NE(history.find("right_reaction_x,right_reaction_y,right_reaction_z"), std::string::npos);
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 5) << "header + load steps 0..3";
  const std::string log = slurp(dir_ / "out" / "log.txt");
  EXPECT_NE(log.find("load step 3/3  t = 1  iterations"), std::string::npos) << log;
  EXPECT_NE(slurp(dir_ / "out" / "run.json").find("\"status\": \"complete\""), std::string::npos);
}

// A load step that does not converge stops the run with status 3, a message, and a history
// row marked converged = 0.
TEST_F(DeckCommandLine, QuasiStaticUnconvergedStepIsReported) {
  const std::string deck = write("deck.yaml", quasi_static_deck("  max_iterations: 3\n"));
  const Result r = run_peridot({"run", deck, "-o", (dir_ / "out").string()}, dir_);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("error: load step 1 did not converge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("relaxation did not converge in 3 iterations"), std::string::npos) << r.err;
  const std::string history = slurp(dir_ / "out" / "history.csv");
  const std::string last = history.substr(history.rfind('\n', history.size() - 2) + 1);
  EXPECT_EQ(last.rfind("1,", 0), 0u) << history;
  EXPECT_NE(last.find(",0,0,"), std::string::npos) << "converged = 0, break passes 0: " << last;
  EXPECT_NE(slurp(dir_ / "out" / "run.json").find("\"status\": \"not_converged\""),
            std::string::npos);
  // on_failure: continue runs every step and warns.
  const std::string deck2 =
      write("deck2.yaml", quasi_static_deck("  max_iterations: 3\n  on_failure: continue\n"));
  const Result r2 = run_peridot({"run", deck2, "-o", (dir_ / "out2").string()}, dir_);
  EXPECT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.err.find("warning: 3 load step(s) did not converge"), std::string::npos) << r2.err;
}

// A fictitious density far below the stability bound makes relaxation diverge: it is detected,
// reported, and the solve restarts with a heavier density and converges.
TEST_F(DeckCommandLine, QuasiStaticDivergenceIsDetectedAndRecovered) {
  const std::string deck = write("deck.yaml", quasi_static_deck("  density_factor: 0.02\n"));
  const Result r = run_peridot({"run", deck, "-o", (dir_ / "out").string()}, dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("relaxation diverged"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("restarted with a 4x heavier fictitious density"), std::string::npos)
      << r.err;
}
