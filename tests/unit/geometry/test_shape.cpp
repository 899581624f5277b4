// Primitives: node counts and volumes match their geometry; jitter; node files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>

#include <sys/stat.h>

#include "peridot/core/error.hpp"
#include "peridot/geometry/lattice.hpp"

using namespace peridot;
using namespace peridot::geometry;

namespace {
double total_volume(const NodeCloud& c) {
  double v = 0;
  for (double x : c.volume) v += x;
  return v;
}
}  // namespace

TEST(Geometry, BoxFillsExactly) {
  const Box box({0, 0, 0}, {0.2, 0.1, 0.009});
  const auto cloud = fill_lattice(box, 1e-3);
  EXPECT_EQ(cloud.position.size(), 200u * 100u * 9u);
  EXPECT_NEAR(total_volume(cloud), box.volume(), 1e-10 * box.volume());  // summation round-off
  for (const Vec3& p : cloud.position) ASSERT_TRUE(box.contains(p, 0.0));
  // Cell centres: the first node sits half a spacing in from the corner.
  double xmin = 1, ymin = 1, zmin = 1;
  for (const Vec3& p : cloud.position) {
    xmin = std::min(xmin, p.x);
    ymin = std::min(ymin, p.y);
    zmin = std::min(zmin, p.z);
  }
  EXPECT_NEAR(xmin, 0.5e-3, 1e-15);
  EXPECT_NEAR(ymin, 0.5e-3, 1e-15);
  EXPECT_NEAR(zmin, 0.5e-3, 1e-15);
}

TEST(Geometry, SphereVolumeConverges) {
  const Sphere s({0.1, -0.2, 0.3}, 1.0);
  const auto coarse = fill_lattice(s, 0.1), fine = fill_lattice(s, 0.05);
  const double e_coarse = std::abs(total_volume(coarse) / s.volume() - 1);
  const double e_fine = std::abs(total_volume(fine) / s.volume() - 1);
  EXPECT_LT(e_coarse, 0.02);
  EXPECT_LT(e_fine, 0.01);
  EXPECT_NEAR(s.volume(), 4.0 / 3.0 * std::numbers::pi, 1e-12);
}

TEST(Geometry, CylinderSolidHollowAndTilted) {
  const Cylinder solid({0, 0, 0}, {0, 0, 1}, 0.5, 0.0, 2.0);
  const auto c = fill_lattice(solid, 0.025);
  EXPECT_NEAR(total_volume(c) / solid.volume(), 1.0, 0.01);
  const Cylinder hollow({0, 0, 0}, {0, 0, 1}, 0.5, 0.3, 2.0);
  const auto h = fill_lattice(hollow, 0.025);
  EXPECT_NEAR(total_volume(h) / hollow.volume(), 1.0, 0.02);
  for (const Vec3& p : h.position) {
    const double r = std::hypot(p.x, p.y);
    ASSERT_GE(r, 0.3 - 1e-9);
    ASSERT_LE(r, 0.5 + 1e-9);
  }
  // Axis along (1,1,0): same volume, bounds cover the rotated body.
  const Cylinder tilted({0, 0, 0}, {1, 1, 0}, 0.5, 0.0, 2.0);
  const auto t = fill_lattice(tilted, 0.025);
  EXPECT_NEAR(total_volume(t) / tilted.volume(), 1.0, 0.01);
}

namespace {
// The nose's volume pi * integral of rho(z)^2, by composite Simpson quadrature of the profile
// rho(z) = sqrt(R^2 - z^2) - (R - r), independently of the closed form.
double ogive_nose_by_quadrature(double r, double crh) {
  const double R = 2 * crh * r, c = R - r, Ln = std::sqrt(R * R - c * c);
  const int n = 20000;  // even
  const double h = Ln / n;
  auto f = [&](double z) {
    const double rho = std::sqrt(std::max(0.0, R * R - z * z)) - c;
    return rho * rho;
  };
  double sum = f(0) + f(Ln);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * f(k * h);
  return std::numbers::pi * sum * h / 3;
}
}  // namespace

TEST(Geometry, OgiveVolumeMatchesQuadratureAndTheHemisphere) {
  for (const double crh : {0.5, 0.75, 1.0, 3.0, 10.0}) {
    const double r = 0.0127, L = 0.05;
    const Ogive o({0, 0, 0}, {0, 0, 1}, r, L, crh);
    const double nose = ogive_nose_by_quadrature(r, crh);
    const double R = 2 * crh * r;
    EXPECT_NEAR(o.nose_length(), std::sqrt(R * R - (R - r) * (R - r)), 1e-15) << crh;
    EXPECT_NEAR(o.volume(), std::numbers::pi * r * r * L + nose, 1e-9 * o.volume()) << crh;
  }
  // CRH 0.5: a hemisphere on the shank.
  const Ogive hemi({0, 0, 0}, {0, 0, 1}, 1.0, 0.0, 0.5);
  EXPECT_NEAR(hemi.nose_length(), 1.0, 1e-15);
  EXPECT_NEAR(hemi.volume(), 2.0 / 3.0 * std::numbers::pi, 1e-14);
  for (const Vec3 p : {Vec3{0, 0, 0.999}, Vec3{0.7, 0, 0.7}, Vec3{0, -0.5, 0.85}})
    EXPECT_EQ(hemi.contains(p, 0), norm(p) <= 1) << p.x << " " << p.y << " " << p.z;
}

TEST(Geometry, OgiveContainsItsProfileAndConvergesUnderFill) {
  // The Hanchak projectile's nose (r = 12.7 mm, CRH 3) on a 0.1 m shank, axis along (1, 1, 1).
  const double r = 0.0127, L = 0.1;
  const Vec3 base{0.01, -0.02, 0.03}, axis = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};
  const Ogive o(base, {1, 1, 1}, r, L, 3.0);
  const double R = 6 * r, c = R - r, Ln = o.nose_length();
  // Points on either side of the profile, the shank and the tip, in an off-axis direction.
  const Vec3 side = (1.0 / std::sqrt(2.0)) * Vec3{1, -1, 0};
  auto at = [&](double t, double rho) { return base + t * axis + rho * side; };
  for (double z : {0.0, 0.3 * Ln, 0.7 * Ln, 0.95 * Ln}) {
    const double rho = std::sqrt(R * R - z * z) - c;
    EXPECT_TRUE(o.contains(at(L + z, rho * (1 - 1e-9)), 0)) << z;
    EXPECT_FALSE(o.contains(at(L + z, rho + 1e-6), 0)) << z;
    EXPECT_TRUE(o.contains(at(L + z, rho + 1e-6), 2e-6)) << z;  // within tol
  }
  EXPECT_TRUE(o.contains(at(0.5 * L, r), 0));
  EXPECT_FALSE(o.contains(at(-1e-6, 0), 0));
  EXPECT_TRUE(o.contains(at(L + Ln, 0), 1e-12));
  EXPECT_FALSE(o.contains(at(L + Ln + 1e-6, 0), 0));
  EXPECT_TRUE(o.contains(at(L + Ln + 1e-6, 0), 1.1e-6));  // beyond the tip: distance to it
  EXPECT_FALSE(o.contains(at(L + Ln + 1e-6, 0), 0.9e-6));
  // The bounds hold every node, and the filled volume converges to the exact one.
  double first = -1, err = 1;
  for (const double dx : {2.0e-3, 1.0e-3, 0.5e-3}) {
    const auto cloud = fill_lattice(o, dx);
    const Aabb b = o.bounds();
    for (const Vec3& p : cloud.position) {
      ASSERT_TRUE(o.contains(p, 1e-9 * dx));
      for (int d = 0; d < 3; ++d) ASSERT_TRUE(p[d] >= b.lo[d] && p[d] <= b.hi[d]);
    }
    err = std::abs(total_volume(cloud) / o.volume() - 1);
    if (first < 0) first = err;
    std::printf("ogive fill dx %.1e: %zu nodes, volume error %.3g%%\n", dx, cloud.position.size(),
                100 * err);
    EXPECT_LT(err, 0.05) << dx;
  }
  EXPECT_LT(err, 0.005);
  EXPECT_LT(err, first);
}

TEST(Geometry, UnionAndDifference) {
  auto a = std::make_shared<Box>(Vec3{0, 0, 0}, Vec3{1, 1, 1});
  auto b = std::make_shared<Box>(Vec3{1, 0, 0}, Vec3{2, 1, 1});
  const Union u({a, b});
  EXPECT_EQ(fill_lattice(u, 0.1).position.size(), 20u * 10u * 10u);
  auto hole = std::make_shared<Box>(Vec3{0.2, 0.2, 0.2}, Vec3{0.8, 0.8, 0.8});
  const Difference d(a, hole);
  EXPECT_EQ(fill_lattice(d, 0.1).position.size(), 1000u - 216u);
  auto ball = std::make_shared<Sphere>(Vec3{0.5, 0.5, 0.5}, 0.3);
  const Difference holed(a, ball);
  const auto cloud = fill_lattice(holed, 0.02);
  EXPECT_NEAR(total_volume(cloud) / holed.volume(), 1.0, 0.01);
}

// A rank's share of a lattice (a slice of its rows, jittered from its first node's index) is
// bitwise the same slice of the whole jittered lattice, in 3D and 2D.
TEST(Geometry, LatticeSharesAreSlicesOfTheWholeLattice) {
  const Cylinder cyl({0.01, -0.02, 0.0}, {0, 0.3, 1}, 0.33, 0.0, 0.71);
  for (const double thickness : {0.0, 0.01}) {
    const int dim = thickness > 0 ? 2 : 3;
    const Shape& shape = cyl;
    auto whole = fill_lattice(shape, 0.05, thickness);
    apply_jitter(whole, 0.05, 0.3, 77, dim);
    const LatticeGrid g = lattice_grid(shape, 0.05, thickness);
    for (const long parts : {1L, 3L, 7L}) {
      std::size_t first = 0;
      for (long r = 0; r < parts; ++r) {
        NodeCloud share;
        fill_lattice_rows(shape, g, g.rows() * r / parts, g.rows() * (r + 1) / parts, share);
        apply_jitter(share, 0.05, 0.3, 77, dim, first);
        for (std::size_t i = 0; i < share.position.size(); ++i) {
          ASSERT_LT(first + i, whole.position.size());
          for (int d = 0; d < 3; ++d)
            ASSERT_EQ(share.position[i][d], whole.position[first + i][d]) << r << " " << i;
          ASSERT_EQ(share.volume[i], whole.volume[first + i]);
        }
        first += share.position.size();
      }
      EXPECT_EQ(first, whole.position.size());
    }
  }
}

TEST(Geometry, JitterIsBoundedAndReproducible) {
  const Box box({0, 0, 0}, {1, 1, 1});
  auto a = fill_lattice(box, 0.1), b = a, c = a;
  const auto ref = a;
  apply_jitter(a, 0.1, 0.05, 11);
  apply_jitter(b, 0.1, 0.05, 11);
  apply_jitter(c, 0.1, 0.05, 12);
  double maxd = 0;
  bool differs = false;
  for (std::size_t i = 0; i < a.position.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      maxd = std::max(maxd, std::abs(a.position[i][d] - ref.position[i][d]));
      ASSERT_EQ(a.position[i][d], b.position[i][d]);
      differs |= a.position[i][d] != c.position[i][d];
    }
  EXPECT_LE(maxd, 0.005 + 1e-15);
  EXPECT_GT(maxd, 0.004);  // the whole range is used
  EXPECT_TRUE(differs);
}

// A node file read in P parts (each the lines that start in its 1/P of the bytes) gives the
// whole read's nodes, volumes and lines, in order, whatever the line ends, comments, blank and
// long lines, and for more parts than lines (empty parts).
// A node file that is a pipe has no size to split into parts: an input error naming it (the
// region setup then reads the file whole, as one process does), not a read past its end.
TEST(Geometry, NodeFileThatIsAPipeIsNotReadInParts) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "peridot_fifo_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "nodes.fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // The writer only opens the pipe (its open and the reader's wait for each other) and writes
  // nothing: a write after the reader has gone would raise SIGPIPE.
  std::thread writer([&] { std::ofstream{fifo}; });
  try {
    (void)geometry::read_node_file_part(fifo, 1, 2);
    ADD_FAILURE() << "a pipe was read in parts";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot seek"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nodes.fifo"), std::string::npos) << e.what();
  }
  writer.join();
  std::filesystem::remove_all(dir);
}

TEST(Geometry, NodeFileReadInPartsGivesTheWholeFile) {
  const auto path = std::filesystem::temp_directory_path() / "peridot_nodes_parts_test.txt";
  std::string many = "# header\n";
  for (int i = 0; i < 50; ++i) {
    many += std::to_string(i) + "e-3 0.5 -1 " + std::to_string(1 + i % 2) + " 1e-9";
    many += i % 5 == 0 ? "   # a comment that runs on for a while, longer than most lines\n"
                       : (i % 7 == 0 ? "\r\n\n\t\n# note\n" : "\n");
  }
  for (const std::string& text :
       {many, many.substr(0, many.size() - 1), std::string(), std::string("\n"),
        std::string("0 0 0 1 1e-9"), std::string("\n\n0 0 0 1 1e-9\n\n")}) {
    {
      std::ofstream f(path, std::ios::binary);
      f << text;
    }
    for (const long block : {-1L, 2L}) {
      const auto whole = read_node_file(path.string(), block);
      for (int parts = 1; parts <= 9; ++parts) {
        NodeCloud joined;
        int first = 1;
        for (int p = 0; p < parts; ++p) {
          const NodeFilePart part = read_node_file_part(path.string(), p, parts);
          parse_node_file_part(path.string(), part, first, block, joined);
          first += static_cast<int>(part.lines);
        }
        EXPECT_EQ(first - 1, static_cast<int>(std::count(text.begin(), text.end(), '\n') +
                                              (!text.empty() && text.back() != '\n')));
        ASSERT_EQ(joined.position.size(), whole.position.size()) << parts << " parts";
        EXPECT_EQ(joined.line, whole.line) << parts << " parts";
        EXPECT_EQ(joined.volume, whole.volume);
        for (std::size_t i = 0; i < whole.position.size(); ++i)
          EXPECT_EQ(joined.position[i].x, whole.position[i].x);
      }
    }
  }
  // A bad line is the same error in whichever part it falls.
  {
    std::ofstream f(path, std::ios::binary);
    f << many << "0 0 oops 1 1e-9\n" << many;
  }
  std::string expected;
  try {
    read_node_file(path.string(), -1);
  } catch (const InputError& e) {
    expected = e.what();
  }
  ASSERT_NE(
      expected.find(":" + std::to_string(std::count(many.begin(), many.end(), '\n') + 1) + ":"),
      std::string::npos)
      << expected;
  for (int parts = 1; parts <= 9; ++parts) {
    std::string got;
    int first = 1;
    NodeCloud joined;
    for (int p = 0; p < parts; ++p) {
      const NodeFilePart part = read_node_file_part(path.string(), p, parts);
      try {
        if (got.empty()) parse_node_file_part(path.string(), part, first, -1, joined);
      } catch (const InputError& e) {
        got = e.what();
      }
      first += static_cast<int>(part.lines);
    }
    EXPECT_EQ(got, expected) << parts << " parts";
  }
  std::filesystem::remove(path);
}

// A node file of more than 2^31 lines: both readers (read_node_file's, here on a stream, and the
// parts' parser) count lines in 64 bits, so that the nodes' lines and the errors name the line
// exactly past 2^31 and 2^32. The numbering starts at a synthetic offset (no multi-GB file).
TEST(Geometry, NodeFileLinesPast2To31AreNumberedExactly) {
  const std::string path = "big_nodes.txt";
  const std::string good = "0 0 0 1 1e-9\n# a comment\n1e-3 0 0 1 1e-9\n2e-3 0 0 1 1e-9\n";
  const std::string bad = "0 0 0 1 1e-9\n0 0 0 1 1e-9\n0 0 oops 1 1e-9\n";
  for (const std::int64_t first :
       {(std::int64_t{1} << 31) - 2, (std::int64_t{1} << 32) - 1, std::int64_t{5000000000}}) {
    const std::vector<std::int64_t> lines = {first, first + 2, first + 3};
    NodeCloud streamed, parsed;
    std::istringstream in(good);
    read_node_lines(in, path, first, -1, streamed);
    parse_node_file_part(path, NodeFilePart{good, 4}, first, -1, parsed);
    EXPECT_EQ(streamed.line, lines);
    EXPECT_EQ(parsed.line, lines);
    ASSERT_EQ(parsed.position.size(), 3u);
    EXPECT_EQ(parsed.position[2].x, 2e-3);
    const std::string where = path + ":" + std::to_string(first + 2) + ":";
    try {
      std::istringstream bad_in(bad);
      NodeCloud c;
      read_node_lines(bad_in, path, first, -1, c);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
    try {
      NodeCloud c;
      parse_node_file_part(path, NodeFilePart{bad, 3}, first, -1, c);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
}

TEST(Geometry, NodeFileReadsAndFilters) {
  const auto path = std::filesystem::temp_directory_path() / "peridot_nodes_test.txt";
  {
    std::ofstream f(path);
    f << "# x y z block volume\n0 0 0 1 1e-9\n\n1e-3 0 0 2 2e-9  # trailing comment\n"
         "2e-3 0 0 1 1e-9\n";
  }
  const auto all = read_node_file(path.string(), -1);
  EXPECT_EQ(all.position.size(), 3u);
  EXPECT_DOUBLE_EQ(all.volume[1], 2e-9);
  const auto one = read_node_file(path.string(), 1);
  EXPECT_EQ(one.position.size(), 2u);
  EXPECT_DOUBLE_EQ(one.position[1].x, 2e-3);
  {
    std::ofstream f(path);
    f << "0 0 0 1 1e-9\n0 0 oops 1 1e-9\n";
  }
  try {
    read_node_file(path.string(), -1);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":2"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}
