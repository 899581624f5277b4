// `peridot post jintegral` on exact fields: Williams' near-tip displacements of modes I and II
// (plane stress and plane strain, the crack along any direction) sampled on a lattice give
// J = (K_I² + K_II²)/E′ within 1% on every annulus; and a synthetic run folder (frame, run.json
// with the model's record) gives the same J through the deck's material, and its bad inputs are
// errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "peridot/core/error.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/jintegral.hpp"

namespace peridot {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// Williams' leading term about a tip at `tip`, the crack behind it along −e1 (e1 at angle
// alpha), on a square lattice of spacing dx and half-width L (nodes at half spacings, none on
// the crack line when alpha = 0). layers > 0: a 3D plate of that many layers (z from 0), the
// plane-strain field the same in each (u_z = 0).
post::JFields k_field(double KI, double KII, double E, double nu, bool plane_strain, double alpha,
                      Vec3 tip, double dx = 1e-3, double L = 0.04, double h = 1e-3,
                      int layers = 0) {
  const double mu = E / (2 * (1 + nu));
  const double kappa = plane_strain ? 3 - 4 * nu : (3 - nu) / (1 + nu);
  const double c = std::cos(alpha), s = std::sin(alpha);
  post::JFields f;
  f.dimension = layers > 0 ? 3 : 2;
  const int n = static_cast<int>(std::lround(L / dx));
  for (int k = 0; k < std::max(layers, 1); ++k)
    for (int i = -n; i < n; ++i)
      for (int j = -n; j < n; ++j) {
        const double X = (i + 0.5) * dx, Y = (j + 0.5) * dx;  // crack axes
        const double r = std::hypot(X, Y), th = std::atan2(Y, X);
        const double a = std::sqrt(r / (2 * kPi)) / (2 * mu), ch = std::cos(th / 2),
                     sh = std::sin(th / 2);
        const double ux =
            a * (KI * ch * (kappa - 1 + 2 * sh * sh) + KII * sh * (kappa + 1 + 2 * ch * ch));
        const double uy =
            a * (KI * sh * (kappa + 1 - 2 * ch * ch) - KII * ch * (kappa - 1 - 2 * sh * sh));
        const double z = layers > 0 ? (k + 0.5) * dx : 0;
        f.positions.insert(f.positions.end(), {tip.x + c * X - s * Y, tip.y + s * X + c * Y, z});
        f.displacement.insert(f.displacement.end(), {c * ux - s * uy, s * ux + c * uy, 0});
        f.volume.push_back(layers > 0 ? dx * dx * dx : dx * dx * h);
      }
  f.cracks.push_back(post::JFields::segment(tip, Vec3{tip.x - 2 * L * c, tip.y - 2 * L * s, 0}));
  return f;
}

post::JOptions annulus(double inner, double outer, Vec3 tip, double alpha, double rho = 3.015e-3) {
  post::JOptions o;
  o.tip = tip;
  o.inner = inner;
  o.radius = outer;
  o.direction = {std::cos(alpha), std::sin(alpha), 0};
  o.gradient_radius = rho;
  return o;
}

TEST(PostJIntegral, WilliamsFieldGivesKSquaredOverEPrime) {
  const double E = 3e9, KI = 1e6;
  for (bool strain : {false, true}) {
    const double nu = strain ? 0.25 : 1.0 / 3.0;
    const post::JMaterial mat{E, nu, strain, 1e-3};
    const double e_prime = strain ? E / (1 - nu * nu) : E;
    const double expected = KI * KI / e_prime;
    const post::JFields f = k_field(KI, 0, E, nu, strain, 0, {0, 0, 0});
    for (auto [rin, rout] :
         {std::pair{6e-3, 12e-3}, std::pair{10e-3, 20e-3}, std::pair{15e-3, 30e-3}}) {
      const auto r = post::jintegral(f, mat, annulus(rin, rout, {0, 0, 0}, 0));
      std::printf("Williams mode I, plane %s, %.0f < r < %.0f mm: J / (K^2/E') = %.4f\n",
                  strain ? "strain" : "stress", rin * 1e3, rout * 1e3, r.j / expected);
      EXPECT_NEAR(r.j, expected, 0.01 * expected) << (strain ? "strain" : "stress") << " " << rin;
      EXPECT_NEAR(r.k, KI, 0.005 * KI);
      EXPECT_GT(r.cut_pairs, 0u);
      EXPECT_EQ(r.singular, 0u);
    }
    // Left uncut, the gradient straddles the faces: J is wrong.
    post::JFields uncut = f;
    uncut.cracks.clear();
    const auto bad = post::jintegral(uncut, mat, annulus(6e-3, 12e-3, {0, 0, 0}, 0));
    EXPECT_GT(std::abs(bad.j - expected), 0.1 * expected) << bad.j / expected;
  }
}

TEST(PostJIntegral, MixedModeAlongAnyDirection) {
  const double E = 70e9, nu = 0.3, KI = 2e6, KII = 1e6, alpha = 0.7;
  const Vec3 tip{0.003, -0.002, 0};
  const post::JMaterial mat{E, nu, true, 1e-3};
  const double expected = (KI * KI + KII * KII) * (1 - nu * nu) / E;
  const post::JFields f = k_field(KI, KII, E, nu, true, alpha, tip);
  const auto r = post::jintegral(f, mat, annulus(8e-3, 16e-3, tip, alpha));
  std::printf("Williams mixed mode at 40 degrees: J / ((KI^2 + KII^2)/E') = %.4f\n",
              r.j / expected);
  EXPECT_NEAR(r.j, expected, 0.01 * expected);
  // The crack's direction matters: along −e1 the "crack" is the ligament.
  const auto wrong = post::jintegral(f, mat, annulus(8e-3, 16e-3, tip, alpha + kPi));
  EXPECT_GT(std::abs(wrong.j - expected), 0.5 * expected);
}

TEST(PostJIntegral, ThreeDimensionalPlateAveragesThroughTheThickness) {
  // The plane-strain field in a plate of 4 layers: the 3D gradient and Hooke's law give the
  // same J, per unit thickness of the 4 mm plate.
  const double E = 3e9, nu = 0.3, KI = 1e6, expected = KI * KI * (1 - nu * nu) / E;
  const post::JFields f = k_field(KI, 0, E, nu, true, 0, {0, 0, 0}, 1e-3, 0.04, 1e-3, 4);
  const post::JMaterial mat{E, nu, true, 4e-3};
  const auto r = post::jintegral(f, mat, annulus(10e-3, 20e-3, {0, 0, 0}, 0));
  std::printf("Williams mode I in a 4-layer 3D plate: J / (K^2/E') = %.4f\n", r.j / expected);
  EXPECT_NEAR(r.j, expected, 0.01 * expected);
  EXPECT_EQ(r.singular, 0u);
}

TEST(PostJIntegral, ModuliFromAnyTwo) {
  const double K = 3.9e9, G = 0.93e9, E = 9 * K * G / (3 * K + G),
               nu = (3 * K - 2 * G) / (2 * (3 * K + G));
  for (auto [k, g, e, v] : {std::tuple<std::optional<double>, std::optional<double>,
                                       std::optional<double>, std::optional<double>>{K, G, {}, {}},
                            {{}, {}, E, nu},
                            {{}, G, E, {}},
                            {K, {}, E, {}},
                            {K, {}, {}, nu},
                            {{}, G, {}, nu}}) {
    const auto [E2, nu2] = post::youngs_and_poisson("lps", k, g, e, v, true);
    EXPECT_NEAR(E2, E, 1e-6 * E);
    EXPECT_NEAR(nu2, nu, 1e-12);
  }
  EXPECT_DOUBLE_EQ(post::youngs_and_poisson("pmb", {}, {}, 1e9, {}, false)[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(post::youngs_and_poisson("pmb", 1e9, {}, {}, {}, true)[0], 1.5e9);
  EXPECT_THROW(post::youngs_and_poisson("lps", K, {}, {}, {}, true), InputError);
}

// A run folder holding one frame of the mode-I field, with its model in run.json.
fs::path write_run(const post::JFields& f, int dimension) {
  const fs::path dir = fs::temp_directory_path() / ("peridot-post-j-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "fields");
  std::vector<std::int32_t> block(f.volume.size(), 0);
  output::write_vtu(dir / "fields/step_00000010.vtu", f.volume.size(), f.positions.data(),
                    {{"displacement", 3, f.displacement.data()},
                     {"volume", 1, f.volume.data()},
                     {"block", 1, block.data()}});
  output::PvdWriter(dir / "fields.pvd").add(2.5, "fields/step_00000010.vtu");
  // run.json's record of the model (run/run_record.hpp), as a run writes it.
  std::ofstream(dir / "run.json")
      << "{\"status\": \"complete\", \"dimension\": " << dimension
      << ", \"blocks\": [{\"name\": \"plate\", \"material\": \"m\", \"model\": \"lps\", "
      << "\"spacing\": 1.0e-3, \"horizon\": 3.015e-3, \"nodes\": [0, " << f.volume.size()
      << "]}], \"precracks\": [{\"corner\": [-0.08, 0, -1], \"edge1\": [0.08, 0, 0], "
      << "\"edge2\": [0, 0, 2]}], \"node_sets\": [], \"materials\": {\"m\": {\"model\": "
      << "\"lps\", \"bulk_modulus\": 5.0e9, \"shear_modulus\": 3.0e9, "
      << "\"critical_stretch\": 0.5}}, \"plane\": \"strain\", \"thickness\": 1.0e-3}\n";
  return dir;
}

TEST(PostJIntegral, RunFolderUsesTheDecksMaterialAndRejectsBadInput) {
  const double K = 5e9, G = 3e9, E = 9 * K * G / (3 * K + G),
               nu = (3 * K - 2 * G) / (2 * (3 * K + G));
  const post::JFields f = k_field(1e6, 0, E, nu, true, 0, {0, 0, 0});
  const fs::path dir = write_run(f, 2);
  post::JOptions o;
  o.tip = {0, 0, 0};
  o.radius = 0.016;
  const auto r = post::jintegral_of_run(dir, o);
  EXPECT_NEAR(r.material.youngs, E, 1e-6 * E);
  EXPECT_NEAR(r.material.poisson, nu, 1e-12);
  EXPECT_TRUE(r.material.plane_strain);
  EXPECT_DOUBLE_EQ(r.time, 2.5);
  EXPECT_DOUBLE_EQ(r.horizon, 3.015e-3);
  EXPECT_DOUBLE_EQ(r.inner, 0.008);
  const auto direct = post::jintegral(f, {E, nu, true, 1e-3}, annulus(0.008, 0.016, {0, 0, 0}, 0));
  EXPECT_NEAR(r.j, direct.j, 1e-9 * direct.j);
  EXPECT_NEAR(r.j, 1e12 * (1 - nu * nu) / E, 0.01 * r.j);

  auto fails = [&](const fs::path& d, post::JOptions opt, const std::string& says) {
    try {
      post::jintegral_of_run(d, opt);
      ADD_FAILURE() << "no error; expected one saying '" << says << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  post::JOptions small = o;
  small.radius = 0.01;  // r_in = 5 mm < 2 delta
  fails(dir, small, "less than 2 horizons");
  post::JOptions outside = o;
  outside.tip = {0.1, 0, 0};
  fails(dir, outside, "outside the body");
  post::JOptions frame = o;
  frame.frame = 3;
  fails(dir, frame, "the run has 1 frames");
  fails(dir / "nothing", o, "nothing");
  {  // A run.json without the materials (written before they were recorded).
    std::ifstream in(dir / "run.json");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    in.close();
    text.replace(text.find(", \"materials\""),
                 text.find("}}, \"plane\"") + 2 - text.find(", \"materials\""), "");
    std::ofstream(dir / "run.json") << text;
    fails(dir, o, "has no key 'materials'");
  }
  // A 3D run: the plate of 4 layers (thickness from the nodes' extent), plane strain by default.
  const fs::path dir3 =
      write_run(k_field(1e6, 0, E, nu, true, 0, {0, 0, 0}, 1e-3, 0.04, 1e-3, 4), 3);
  const auto r3 = post::jintegral_of_run(dir3, o);
  EXPECT_NEAR(r3.material.thickness, 4e-3, 1e-12);
  EXPECT_NEAR(r3.j, 1e12 * (1 - nu * nu) / E, 0.01 * r3.j);
  output::PvdWriter empty(dir3 / "fields.pvd");
  empty.resume({});
  fails(dir3, o, "lists no frame");
  fs::remove_all(dir);
}

TEST(PostJIntegral, CommandLineWritesJsonAndExitsTwoOnBadInput) {
  const double K = 5e9, G = 3e9, E = 9 * K * G / (3 * K + G),
               nu = (3 * K - 2 * G) / (2 * (3 * K + G));
  const fs::path dir = write_run(k_field(1e6, 0, E, nu, true, 0, {0, 0, 0}), 2);
  auto cli = [&](const std::string& args, std::string* out) {
    const fs::path log = dir / "cli.txt";
    const std::string cmd = std::string(PERIDOT_BINARY) + " post jintegral " + dir.string() + " " +
                            args + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(log);
    *out = std::string(std::istreambuf_iterator<char>(in), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out;
  ASSERT_EQ(cli("--tip 0,0 --radius 0.014,0.02", &out), 0) << out;
  EXPECT_NE(out.find("plane strain"), std::string::npos) << out;
  std::ifstream json(dir / "jintegral.json");
  const std::string text((std::istreambuf_iterator<char>(json)), {});
  EXPECT_NE(text.find("\"domains\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"outer\": 0.02"), std::string::npos) << text;
  EXPECT_EQ(cli("--tip 0,0 --radius 0.01", &out), 2);
  EXPECT_NE(out.find("less than 2 horizons"), std::string::npos) << out;
  EXPECT_EQ(cli("--tip 0.5,0 --radius 0.02", &out), 2);
  EXPECT_NE(out.find("outside the body"), std::string::npos) << out;
  EXPECT_EQ(cli("--tip 0 --radius 0.02", &out), 2);
  EXPECT_NE(out.find("expected X,Y"), std::string::npos) << out;
  EXPECT_EQ(cli("--tip 0,0 --radius 0.02 --plane sideways", &out), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace peridot
