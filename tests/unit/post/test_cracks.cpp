// Crack measurement (post/cracks.*) on synthetic damage fields with known cracks: a damage
// band of the shape real peridynamic damage has (1 on the crack line, falling linearly to 0 at
// a distance w ~ the horizon), on square lattices (some jittered, some 3D plates).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/cracks.hpp"

using namespace peridot;
using post::CrackHistory;
using post::CrackOptions;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double h = 1e-3;   // lattice spacing
constexpr double w = 3 * h;  // damage falls to 0 at this distance from the crack line

struct Lattice {
  std::vector<double> x;  // 3 n
  std::size_t n() const { return x.size() / 3; }
};

// nx × ny nodes (× nz layers) at spacing h, jittered by a fraction of h.
Lattice lattice(int nx, int ny, int nz = 1, double jitter = 0, unsigned seed = 7) {
  Lattice l;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * h, jitter * h);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        l.x.push_back((i + 0.5) * h + u(rng));
        l.x.push_back((j + 0.5) * h + u(rng));
        l.x.push_back(nz == 1 ? 0.0 : (k + 0.5) * h);
      }
  return l;
}

double dist_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  p.z = a.z = b.z = 0;
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - (a + t * ab));
}

// Damage of cracks made of segments (peak value `peak` on the line).
std::vector<double> damage(const Lattice& l, const std::vector<std::pair<Vec3, Vec3>>& segs,
                           double peak = 1.0) {
  std::vector<double> d(l.n(), 0.0);
  for (std::size_t i = 0; i < l.n(); ++i) {
    const Vec3 p{l.x[3 * i], l.x[3 * i + 1], l.x[3 * i + 2]};
    double best = INFINITY;
    for (const auto& [a, b] : segs) best = std::min(best, dist_to_segment(p, a, b));
    d[i] = std::max(0.0, peak * (1 - best / w));
  }
  return d;
}

Vec3 polar(Vec3 from, double len, double deg) {
  return from + len * Vec3{std::cos(deg * kPi / 180), std::sin(deg * kPi / 180), 0};
}

std::vector<double> add(std::vector<double> a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::max(a[i], b[i]);
  return a;
}

// The notch: a pre-crack from the left edge to `tip`, whose nodes are half damaged at t = 0.
std::vector<std::pair<Vec3, Vec3>> notch(Vec3 tip) {
  return {{Vec3{-5 * h, tip.y, 0}, tip}};
}

}  // namespace

TEST(Cracks, StraightCrackFromANotchTip) {
  const Lattice l = lattice(100, 60);
  const Vec3 tip{30 * h, 20 * h, 0};
  const Vec3 end = polar(tip, 40 * h, 60);  // 60° to the notch axis, 40 spacings long
  const auto d0 = damage(l, notch(tip), 0.5);
  const auto d1 = add(d0, damage(l, {{tip, end}}));
  CrackOptions opt;
  opt.seeds = {tip};
  opt.horizon = w;
  const CrackHistory hist = post::analyze_cracks(l.x, {d0, d1}, {0.0, 1e-5}, opt);
  ASSERT_EQ(hist.frames.size(), 2u);
  EXPECT_TRUE(hist.frames[0].branches.empty());  // the notch alone is not a crack
  const auto& fr = hist.frames[1];
  ASSERT_EQ(fr.branches.size(), 1u);
  const auto& b = fr.branches[0];
  EXPECT_EQ(b.parent, -1);
  EXPECT_NEAR(b.angle_deg, 60, 1.0);
  EXPECT_NEAR(b.signed_angle_deg, 60, 1.0);
  ASSERT_EQ(b.segments.size(), 1u);
  EXPECT_NEAR(b.segments[0].angle_deg, 60, 1.0);
  EXPECT_NEAR(b.length, 40 * h, h);
  ASSERT_EQ(fr.tips.size(), 1u);
  EXPECT_LT(norm(fr.tips[0].position - end), 1.5 * h);
  EXPECT_NEAR(fr.tips[0].length, 40 * h, h);
  EXPECT_TRUE(fr.forks.empty());
  EXPECT_TRUE(hist.events.empty());
  // The same crack measured against another direction, and downwards (the mirror image).
  opt.direction = {0, 1, 0};
  EXPECT_NEAR(post::analyze_cracks(l.x, {d0, d1}, {0.0, 1e-5}, opt).frames[1].branches[0].angle_deg,
              30, 1.0);
}

TEST(Cracks, KinkedCrack) {
  const Lattice l = lattice(110, 70);
  const Vec3 tip{20 * h, 35 * h, 0};
  const Vec3 kink = polar(tip, 30 * h, -10);
  const Vec3 end = polar(kink, 30 * h, -55);
  const auto d0 = damage(l, notch(tip), 0.5);
  const auto d1 = add(d0, damage(l, {{tip, kink}, {kink, end}}));
  CrackOptions opt;
  opt.seeds = {tip};
  opt.horizon = w;
  const auto fr = post::analyze_cracks(l.x, {d0, d1}, {0.0, 1.0}, opt).frames[1];
  ASSERT_EQ(fr.branches.size(), 1u);
  const auto& b = fr.branches[0];
  ASSERT_EQ(b.segments.size(), 2u);
  EXPECT_NEAR(b.segments[0].signed_angle_deg, -10, 1.0);
  EXPECT_NEAR(b.segments[1].signed_angle_deg, -55, 1.0);
  EXPECT_NEAR(b.initial_signed_angle_deg, -10, 1.0);  // over the first 5δ = 15 spacings
  EXPECT_NEAR(b.chord_angle_deg, 32.5, 1.0);          // tip to end
  EXPECT_NEAR(b.segments[0].length, 30 * h, h);
  EXPECT_NEAR(b.segments[1].length, 30 * h, h);
  EXPECT_LT(norm(b.segments[0].b - kink), 1.5 * h);
  EXPECT_NEAR(b.length, 60 * h, h);
  EXPECT_TRUE(fr.forks.empty());
}

TEST(Cracks, BranchedCrackGivesTwoBranchesAndOneEvent) {
  const Lattice l = lattice(120, 80);
  const Vec3 tip{20 * h, 40 * h, 0};
  const Vec3 fork = polar(tip, 30 * h, 0);
  const Vec3 up = polar(fork, 40 * h, 32), down = polar(fork, 40 * h, -28);
  const auto d0 = damage(l, notch(tip), 0.5);
  // Three frames: the trunk, the trunk with short branches, the full branches.
  const auto d1 = add(d0, damage(l, {{tip, fork}}));
  const auto d2 = add(
      d0,
      damage(l, {{tip, fork}, {fork, polar(fork, 20 * h, 32)}, {fork, polar(fork, 20 * h, -28)}}));
  const auto d3 = add(d0, damage(l, {{tip, fork}, {fork, up}, {fork, down}}));
  CrackOptions opt;
  opt.seeds = {tip};
  opt.horizon = w;
  const CrackHistory hist = post::analyze_cracks(l.x, {d0, d1, d2, d3}, {0, 1, 2, 3}, opt);
  const auto& fr = hist.frames[3];
  ASSERT_EQ(fr.branches.size(), 3u);
  const auto& trunk = fr.branches[0];
  EXPECT_EQ(trunk.parent, -1);
  EXPECT_NEAR(trunk.angle_deg, 0, 1.0);
  EXPECT_NEAR(trunk.length, 30 * h, h);
  std::vector<double> ang;
  for (int k : {1, 2}) {
    EXPECT_EQ(fr.branches[k].parent, trunk.id);
    EXPECT_TRUE(fr.branches[k].tip);
    EXPECT_NEAR(fr.branches[k].length, 40 * h, h);
    ang.push_back(fr.branches[k].signed_angle_deg);
  }
  std::sort(ang.begin(), ang.end());
  EXPECT_NEAR(ang[0], -28, 1.0);
  EXPECT_NEAR(ang[1], 32, 1.0);
  ASSERT_EQ(fr.forks.size(), 1u);
  EXPECT_LT(norm(fr.forks[0].position - fork), h);
  EXPECT_EQ(fr.forks[0].branches, 2);
  EXPECT_EQ(fr.tips.size(), 2u);
  // One branching event, when the branches first appear (frame 2), at the fork.
  ASSERT_EQ(hist.events.size(), 1u);
  EXPECT_EQ(hist.events[0].frame, 2);
  EXPECT_LT(norm(hist.events[0].position - fork), 2.5 * h);
  EXPECT_EQ(hist.frames[1].branches.size(), 1u);
}

TEST(Cracks, TipSpeedOfACrackGrowingAtAKnownSpeed) {
  const Lattice l = lattice(120, 40);
  const Vec3 tip{10 * h, 20 * h, 0};
  const double v = 1300.0, dt = 1e-6;  // 1.3 spacings per frame, 20° to x
  std::vector<std::vector<double>> frames;
  std::vector<double> times;
  const auto d0 = damage(l, notch(tip), 0.5);
  for (int k = 0; k < 40; ++k) {
    const double len = v * k * dt;
    frames.push_back(k == 0 ? d0 : add(d0, damage(l, {{tip, polar(tip, len, 20)}})));
    times.push_back(k * dt);
  }
  CrackOptions opt;
  opt.seeds = {tip};
  opt.horizon = w;
  // The tips are placed to a fraction of a spacing; the default fit over 5 frames (5.2
  // spacings of growth) gives the speed within a few percent, on average within 1%.
  const CrackHistory hist = post::analyze_cracks(l.x, frames, times, opt);
  opt.fit_frames = 9;
  const CrackHistory hist9 = post::analyze_cracks(l.x, frames, times, opt);
  int checked = 0;
  double mean = 0;
  for (int k = 15; k < 35; ++k) {
    const auto& fr = hist.frames[k];
    ASSERT_EQ(fr.tips.size(), 1u) << "frame " << k;
    EXPECT_NEAR(fr.tips[0].length, v * k * dt, 0.5 * h) << "frame " << k;
    EXPECT_NEAR(fr.tips[0].speed, v, 0.08 * v) << "frame " << k;
    EXPECT_NEAR(hist9.frames[k].tips[0].speed, v, 0.03 * v) << "frame " << k;
    EXPECT_EQ(fr.tips[0].track, hist.frames[15].tips[0].track);
    mean += fr.tips[0].speed / 20;
    ++checked;
  }
  EXPECT_NEAR(mean, v, 0.01 * v);
  // Before the crack starts, the tip stays at the seed with length 0.
  EXPECT_EQ(hist.frames[0].tips.size(), 1u);
  EXPECT_EQ(hist.frames[0].tips[0].length, 0.0);
  EXPECT_EQ(checked, 20);
}

TEST(Cracks, RobustOnAJitteredLatticeWithNoisyDamage) {
  Lattice l = lattice(100, 75, 1, 0.25);
  const Vec3 tip{30 * h, 20 * h, 0};
  const Vec3 end = polar(tip, 45 * h, 70);
  const auto d0 = damage(l, notch(tip), 0.5);
  auto d1 = add(d0, damage(l, {{tip, end}}));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  for (double& d : d1) d = std::clamp(d + noise(rng), 0.0, 1.0);
  CrackOptions opt;
  opt.seeds = {tip};
  opt.horizon = w;
  opt.spacing = h;
  const auto fr = post::analyze_cracks(l.x, {d0, d1}, {0.0, 1.0}, opt).frames[1];
  ASSERT_EQ(fr.branches.size(), 1u);
  EXPECT_NEAR(fr.branches[0].angle_deg, 70, 2.0);
  EXPECT_NEAR(fr.branches[0].length, 45 * h, 2 * h);
  EXPECT_TRUE(fr.forks.empty());
  // The spacing estimated from the jittered nodes gives the same crack.
  opt.spacing = 0;
  const auto fr2 = post::analyze_cracks(l.x, {d0, d1}, {0.0, 1.0}, opt).frames[1];
  ASSERT_EQ(fr2.branches.size(), 1u);
  EXPECT_NEAR(fr2.branches[0].angle_deg, 70, 2.0);
}

TEST(Cracks, ThinPlateIsProjectedThroughTheThickness) {
  const Lattice l = lattice(100, 60, 4);  // 4 layers: the thin direction is z
  const Vec3 tip{30 * h, 20 * h, 0};
  const Vec3 end = polar(tip, 40 * h, 110);
  const auto d0 = damage(l, notch(tip), 0.5);
  const auto d1 = add(d0, damage(l, {{tip, end}}));
  CrackOptions opt;
  opt.seeds = {tip};
  opt.horizon = w;
  const CrackHistory hist = post::analyze_cracks(l.x, {d0, d1}, {0.0, 1.0}, opt);
  EXPECT_EQ(hist.plane_normal, 2);
  EXPECT_NEAR(hist.spacing, h, 1e-9);
  const auto& fr = hist.frames[1];
  ASSERT_EQ(fr.branches.size(), 1u);
  EXPECT_NEAR(fr.branches[0].angle_deg, 110, 1.0);
  EXPECT_NEAR(fr.branches[0].length, 40 * h, h);
  EXPECT_NEAR(fr.tips[0].position.z, 2 * h, 1e-12);  // the mid-plane
}

TEST(Cracks, SeedsFromPrecracksAndNucleation) {
  const Lattice l = lattice(100, 60);
  // A notch from the left edge to (30, 20): its tip is the interior end only.
  const auto tips =
      post::precrack_tips(l.x, {{Vec3{0, 20 * h, -1}, Vec3{30 * h, 0, 0}, Vec3{0, 0, 2}}}, 2, h);
  ASSERT_EQ(tips.size(), 1u);
  EXPECT_NEAR(tips[0].x, 30 * h, 1e-12);
  EXPECT_NEAR(tips[0].y, 20 * h, 1e-12);
  // An interior crack that no seed names becomes a nucleation site; growing both ways from it
  // gives two branches.
  const Vec3 c{60 * h, 30 * h, 0};
  const auto d1 = damage(l, {{polar(c, 20 * h, 45), polar(c, 20 * h, -135)}});
  CrackOptions opt;
  opt.horizon = w;
  const CrackHistory hist =
      post::analyze_cracks(l.x, {std::vector<double>(l.n(), 0.0), d1}, {0, 1}, opt);
  ASSERT_EQ(hist.seeds.size(), 1u);
  EXPECT_EQ(hist.seed_origin[0], "nucleation");
  double total = 0;
  for (const auto& b : hist.frames[1].branches) {
    total += b.length;
    EXPECT_NEAR(std::fmod(b.signed_angle_deg + 360, 180), 45, 1.5);
  }
  EXPECT_NEAR(total, 40 * h, 2 * h);
}

TEST(Cracks, ReadsARunsOutputFolder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "peridot_cracks_output_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "fields");
  const Lattice l = lattice(100, 60);
  const Vec3 tip{30 * h, 20 * h, 0};
  const auto d0 = damage(l, notch(tip), 0.5);
  const auto d1 = add(d0, damage(l, {{tip, polar(tip, 40 * h, 60)}}));
  output::PvdWriter pvd(dir / "fields.pvd");
  for (int k = 0; k < 2; ++k) {
    const std::string name = "fields/step_" + std::to_string(k) + ".vtu";
    output::write_vtu(dir / name, l.n(), l.x.data(), {{"damage", 1, (k ? d1 : d0).data()}});
    pvd.add(k * 1e-6, name);
  }
  // run.json's record of the model: the spacing, the horizon and the notch (a 2D segment from
  // (0, 0.02) to (0.03, 0.02), as the rectangle through it).
  output::write_atomically(dir / "run.json",
                           R"({"status": "complete", "dimension": 2,
          "blocks": [{"name": "p", "material": "m", "model": "pmb", "spacing": 0.001,
                      "horizon": 0.003, "nodes": [0, 6000]}],
          "precracks": [{"corner": [0, 0.02, -1], "edge1": [0.03, 0, 0], "edge2": [0, 0, 2]}],
          "node_sets": []})");
  const CrackHistory hist = post::analyze_output(dir, CrackOptions{}, "all");
  ASSERT_EQ(hist.seeds.size(), 1u);
  EXPECT_EQ(hist.seed_origin[0], "deck");
  EXPECT_NEAR(hist.horizon, 0.003, 1e-15);
  ASSERT_EQ(hist.frames[1].branches.size(), 1u);
  EXPECT_NEAR(hist.frames[1].branches[0].angle_deg, 60, 1.0);
  post::write_crack_csv(hist, dir / "cracks");
  for (const char* f :
       {"paths.csv", "branches.csv", "segments.csv", "tips.csv", "branching.csv", "seeds.csv"})
    EXPECT_TRUE(fs::exists(dir / "cracks" / f)) << f;
  // Frame selection and its errors.
  // The last frame alone: the notch is still the first frame's damage.
  const CrackHistory last = post::analyze_output(dir, CrackOptions{}, "last");
  ASSERT_EQ(last.frames.size(), 1u);
  EXPECT_EQ(last.frames[0].frame, 1);
  ASSERT_EQ(last.frames[0].branches.size(), 1u);
  EXPECT_NEAR(last.frames[0].branches[0].angle_deg, 60, 1.0);
  EXPECT_EQ(post::select_frames("0,2-4,-1", 8), (std::vector<int>{0, 2, 3, 4, 7}));
  EXPECT_THROW(post::select_frames("3-1", 8), InputError);
  EXPECT_THROW(post::select_frames("9", 8), InputError);
  EXPECT_THROW(post::select_frames("x", 8), InputError);
  fs::remove_all(dir);
}
