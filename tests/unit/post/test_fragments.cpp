// `peridot post fragments` (post/fragments.hpp): the fits recover the scale of samples drawn
// from the Grady-Kipp and Mott forms and tell the two apart, the cumulative distributions of a
// small sample are as counted by hand, the Grady size is REFERENCE.md's, and the command reads
// a real run's fragment table, picks its step and names what is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "../../regression/binary.hpp"
#include "peridot/core/error.hpp"
#include "peridot/post/fragments.hpp"

namespace peridot {
namespace {

namespace fs = std::filesystem;
using post::FragmentPostOptions;

// n masses at the mid-quantiles of N(>m)/N = exp(-(m/mu)^beta): the sample that the form
// describes best, without random draws.
std::vector<double> quantile_sample(std::size_t n, double mu, double beta) {
  std::vector<double> m;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    m.push_back(mu * std::pow(-std::log1p(-u), 1 / beta));
  }
  return m;
}

post::FragmentPost stats(const std::vector<double>& m, FragmentPostOptions opt = {}) {
  std::vector<double> d, v;
  std::vector<std::size_t> nodes;
  for (double x : m) {
    v.push_back(x / 2000);
    d.push_back(std::cbrt(6 * v.back() / std::numbers::pi));
    nodes.push_back(static_cast<std::size_t>(std::ceil(x / 1e-6)));
  }
  return post::fragment_distribution(m, d, nodes, v, opt);
}

TEST(PostFragments, FitsRecoverAGradyKippSampleAndRejectMott) {
  const auto p = stats(quantile_sample(400, 2e-3, 1.0));
  EXPECT_EQ(p.counted, 400u);
  EXPECT_NEAR(p.grady_kipp.mu, 2e-3, 0.02 * 2e-3);
  EXPECT_DOUBLE_EQ(p.grady_kipp.n0, 400);
  // A mid-quantile sample is within 1/(2n) of its own distribution.
  EXPECT_LT(p.grady_kipp.ks, 0.01);
  EXPECT_DOUBLE_EQ(p.mott.beta, 1.0 / 3.0);
  EXPECT_GT(p.mott.ks, 1.36 / std::sqrt(400.0));
}

TEST(PostFragments, FitsRecoverAMottSampleIn2DAnd3D) {
  for (int dim : {2, 3}) {
    const double beta = dim == 2 ? 0.5 : 1.0 / 3.0;
    FragmentPostOptions opt;
    opt.dimension = dim;
    const auto p = stats(quantile_sample(400, 1e-4, beta), opt);
    EXPECT_DOUBLE_EQ(p.mott.beta, beta) << dim;
    EXPECT_NEAR(p.mott.mu, 1e-4, 0.05 * 1e-4) << dim;
    EXPECT_LT(p.mott.ks, 0.01) << dim;
    EXPECT_GT(p.grady_kipp.ks, 1.36 / std::sqrt(400.0)) << dim;
  }
}

TEST(PostFragments, CumulativeDistributionsAsCountedByHand) {
  // Masses 5, 2, 1, 2 (the table's order, heaviest first): ascending 1, 2, 2, 5; a fragment of
  // one node (mass 0.5) is left out with min_nodes 2.
  const std::vector<double> m = {5, 2, 0.5, 1, 2}, d = {5, 2, 0.5, 1, 2.5}, v = {1, 1, 1, 1, 1};
  const std::vector<std::size_t> nodes = {9, 4, 1, 2, 4};
  FragmentPostOptions opt;
  opt.min_nodes = 2;
  const auto p = post::fragment_distribution(m, d, nodes, v, opt);
  EXPECT_EQ(p.fragments, 5u);
  EXPECT_EQ(p.counted, 4u);
  EXPECT_DOUBLE_EQ(p.fragment_mass, 10.5);
  EXPECT_DOUBLE_EQ(p.counted_mass, 10);
  EXPECT_DOUBLE_EQ(p.mean_mass, 2.5);
  EXPECT_DOUBLE_EQ(p.mean_diameter, 2.625);
  EXPECT_DOUBLE_EQ(p.median_diameter, 2.25);
  EXPECT_DOUBLE_EQ(p.mass_weighted_diameter, (25 + 4 + 1 + 5) / 10.0);
  ASSERT_EQ(p.distribution.size(), 4u);
  const double mass[] = {1, 2, 2, 5}, diameter[] = {1, 2, 2.5, 5};
  const std::size_t at_least[] = {4, 3, 3, 1};
  const double number[] = {0.25, 0.5, 0.75, 1}, massf[] = {0.1, 0.3, 0.5, 1};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& r = p.distribution[i];
    EXPECT_DOUBLE_EQ(r.mass, mass[i]) << i;
    EXPECT_DOUBLE_EQ(r.diameter, diameter[i]) << i;  // equal masses keep the table's order
    EXPECT_EQ(r.count_at_least, at_least[i]) << i;
    EXPECT_DOUBLE_EQ(r.number_fraction, number[i]) << i;
    EXPECT_DOUBLE_EQ(r.mass_fraction, massf[i]) << i;
    EXPECT_DOUBLE_EQ(r.grady_kipp, 4 * std::exp(-mass[i] / 2.5)) << i;
  }
  // Mott (3D): mu = (mean m^(1/3))^3.
  const double c = (1 + 2 * std::cbrt(2.0) + std::cbrt(5.0)) / 4;
  EXPECT_NEAR(p.mott.mu, c * c * c, 1e-14);
  // The density of the counted fragments: their mass over their volume.
  EXPECT_DOUBLE_EQ(p.density, 2.5);
}

TEST(PostFragments, GradySizeOfTheSeedAlumina) {
  // REFERENCE.md: rho = 3900, G0 = 53.5 J/m^2 at 250 1/s: s = 17.4 mm.
  FragmentPostOptions opt;
  opt.strain_rate = 250;
  opt.fracture_energy = 53.5;
  opt.density = 3900;
  const auto p = stats({1e-3, 2e-3}, opt);
  EXPECT_NEAR(p.grady_size, 17.4e-3, 0.05e-3);
  EXPECT_DOUBLE_EQ(p.density, 3900);
}

// A run's folder, written by the real binary: the plate of tests/unit/damage/test_fragments.cpp,
// which pre-cracks cut into pieces of 330, 135 and 135 nodes, in 2 steps with a table at each.
class PostFragmentsRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<test::ScratchDir>("peridot-post-fragments");
    std::ofstream(dir_->path() / "plate.yaml") << R"yaml(
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.02, 0.01, 0.003]}}}
materials:
  m: {model: pmb, density: 2000, youngs_modulus: 1.0e9}
precracks:
  - {rectangle: {corner: [0.011, -1, -1], edge1: [0, 3, 0], edge2: [0, 0, 3]}}
  - {rectangle: {corner: [0.011, 0.005, -1], edge1: [1, 0, 0], edge2: [0, 0, 3]}}
solver: {time_step: 1.0e-8, steps: 2}
output: {fields: {every: 1}, history: {every: 1}, fragments: {every: 1, max_damage: 1.0}}
)yaml";
    const auto r = test::run_peridot({"run", "plate.yaml", "-q", "-o", "out"}, dir_->path());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  fs::path out() const { return dir_->path() / "out"; }
  std::unique_ptr<test::ScratchDir> dir_;
};

TEST_F(PostFragmentsRun, ReadsTheLastTableAndTheHistory) {
  const auto p = post::analyze_fragments(out(), {});
  EXPECT_EQ(p.step, 2);
  EXPECT_DOUBLE_EQ(p.time, 2e-8);
  EXPECT_EQ(p.dimension, 3);  // run.json's
  EXPECT_EQ(p.fragments, 3u);
  const double node_mass = 2000 * 1e-9;
  EXPECT_NEAR(p.fragment_mass, 600 * node_mass, 1e-15);
  EXPECT_DOUBLE_EQ(p.dust_mass, 0);
  ASSERT_EQ(p.distribution.size(), 3u);
  EXPECT_NEAR(p.distribution[0].mass, 135 * node_mass, 1e-16);
  EXPECT_NEAR(p.distribution[2].mass, 330 * node_mass, 1e-16);
  EXPECT_EQ(p.distribution[0].count_at_least, 3u);
  EXPECT_NEAR(p.density, 2000, 1e-9);

  FragmentPostOptions opt;
  opt.step = 1;
  opt.min_nodes = 200;
  const auto q = post::analyze_fragments(out(), opt);
  EXPECT_EQ(q.step, 1);
  EXPECT_EQ(q.counted, 1u);
  const auto files = post::write_fragment_post(q, out() / "stats");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "distribution_step_00000001.csv");
  const std::string csv = test::slurp(files[0]);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "mass,equivalent_diameter,nodes,count_at_least,number_fraction,mass_fraction,"
            "grady_kipp_count,mott_count");
  EXPECT_NE(test::slurp(files[1]).find("\"counted\": 1"), std::string::npos);
}

TEST_F(PostFragmentsRun, TheCommandWritesItsFilesAndNamesAMissingStep) {
  auto r = test::run_peridot(
      {"post", "fragments", "out", "--strain-rate", "250", "--fracture-energy", "53.5"},
      dir_->path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("step 2 (t = 2e-08 s): 3 fragments"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Grady size"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out() / "fragment_stats" / "distribution_step_00000002.csv"));
  EXPECT_TRUE(fs::exists(out() / "fragment_stats" / "summary_step_00000002.json"));
  // The figure (python/peridot/plot_fragments.py): a PNG, named on stdout.
  const fs::path png = out() / "fragment_stats" / "fragments_step_00000002.png";
  EXPECT_EQ(test::slurp(png).compare(0, 8, "\x89PNG\r\n\x1a\n"), 0) << r.out;
  EXPECT_NE(r.out.find("wrote out/fragment_stats/fragments_step_00000002.png"), std::string::npos)
      << r.out;
  fs::remove(png);
  r = test::run_peridot({"post", "fragments", "out", "--no-png"}, dir_->path());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(png));
  // A drawing that fails is an error that says the statistics are written.
  r = test::run_peridot({"post", "fragments", "out", "--png", "f.png"}, dir_->path(),
                        {.env = {"PERIDOT_PYTHON=/bin/false"}});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("the statistics are written to out/fragment_stats, but drawing f.png "
                       "failed (plot_fragments.py exit status 1); --no-png skips the figure"),
            std::string::npos)
      << r.err;

  // A file whose step does not fit a long is no table (it used to stop the command: "stol").
  std::ofstream(out() / "fragments" / "step_123456789012345678901.csv") << "x\n";
  r = test::run_peridot({"post", "fragments", "out"}, dir_->path());
  EXPECT_EQ(r.status, 0) << r.err;

  r = test::run_peridot({"post", "fragments", "out", "--step", "7"}, dir_->path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--step 7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has steps 0 to 2, 3 tables"), std::string::npos) << r.err;

  r = test::run_peridot({"post", "fragments", "out", "--strain-rate", "250"}, dir_->path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--fracture-energy"), std::string::npos) << r.err;

  std::ofstream(out() / "fragments" / "step_00000002.csv") << "fragment,nodes,mass\n1,2,x\n";
  r = test::run_peridot({"post", "fragments", "out"}, dir_->path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("step_00000002.csv:2:5: 'x' (column mass) is not a number"),
            std::string::npos)
      << r.err;
}

TEST(PostFragments, AFolderWithoutTablesIsAnInputError) {
  const fs::path dir =
      fs::temp_directory_path() / ("peridot-post-frag-" + std::to_string(getpid()));
  fs::create_directories(dir);
  try {
    post::analyze_fragments(dir, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("output.fragments"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Two blocks far apart (no bond joins them), the second cut in two by a pre-crack: --block
// keeps one block's fragments, by their labels, and gives its largest.
TEST(PostFragments, BlockKeepsThatBlocksFragments) {
  test::ScratchDir dir("peridot-post-fragments-block");
  std::ofstream(dir.path() / "two.yaml") << R"yaml(
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: a, material: m, shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.003]}}}
  - {name: b, material: m, shape: {box: {min: [0.02, 0, 0], max: [0.025, 0.01, 0.003]}}}
materials:
  m: {model: pmb, density: 2000, youngs_modulus: 1.0e9}
precracks:
  - {rectangle: {corner: [0.0222, -1, -1], edge1: [0, 3, 0], edge2: [0, 0, 3]}}
solver: {time_step: 1.0e-8, steps: 1}
output: {fields: {every: 1}, history: {every: 1}, fragments: {every: 1, max_damage: 1.0}}
)yaml";
  auto r = test::run_peridot({"run", "two.yaml", "-q", "-o", "out"}, dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const double node_mass = 2000 * 1e-9;
  const auto all = post::analyze_fragments(dir.path() / "out", {});
  EXPECT_EQ(all.fragments, 3u);
  EXPECT_NEAR(all.largest_mass, 300 * node_mass, 1e-15);
  FragmentPostOptions opt;
  opt.block = "b";
  const auto b = post::analyze_fragments(dir.path() / "out", opt);
  EXPECT_EQ(b.fragments, 2u);
  EXPECT_NEAR(b.fragment_mass, 150 * node_mass, 1e-15);
  EXPECT_NEAR(b.largest_mass, 90 * node_mass, 1e-15);
  EXPECT_TRUE(std::isnan(b.dust_mass));          // not known per block
  EXPECT_DOUBLE_EQ(b.largest_velocity[2], 0.0);  // at rest: the table's vz
  opt.block = "a";
  EXPECT_NEAR(post::analyze_fragments(dir.path() / "out", opt).largest_mass, 300 * node_mass,
              1e-15);

  r = test::run_peridot({"post", "fragments", "out", "--block", "b"}, dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("block b only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.00018 kg the largest"), std::string::npos) << r.out;
  r = test::run_peridot({"post", "fragments", "out", "--block", "rod"}, dir.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rod"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace peridot
