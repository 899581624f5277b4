// Plane (2D) geometry: node counts and areas of the plane shapes, nodes at z = 0 (jitter too),
// 2D pre-crack segments, and the deck errors of 2D models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "../../support.hpp"
#include "peridot/core/error.hpp"
#include "peridot/geometry/lattice.hpp"

using namespace peridot;
using namespace peridot::geometry;

namespace {

constexpr double kPi = std::numbers::pi;

double area_of(const NodeCloud& c, double thickness) {
  double v = 0;
  for (double x : c.volume) v += x;
  return v / thickness;
}

// The InputError message of parsing a deck ("" when it parses).
std::string deck_error(const std::string& yaml) {
  try {
    config::parse_deck(yaml, "test.yaml", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Orientation of r with respect to the line p -> q.
double orient(double px, double py, double qx, double qy, double rx, double ry) {
  return (qx - px) * (ry - py) - (qy - py) * (rx - px);
}

}  // namespace

TEST(Geometry2D, RectangleFillsExactly) {
  const double dx = 1e-3, h = 2e-3;
  const Rectangle r(0, 0, 0.03, 0.02);
  const auto cloud = fill_lattice(r, dx, h);
  // n = L/dx per side, each node a cell of dx^2 h, one layer at z = 0, cell centres.
  EXPECT_EQ(cloud.position.size(), 30u * 20u);
  for (double v : cloud.volume) ASSERT_DOUBLE_EQ(v, dx * dx * h);
  double xmin = 1, ymin = 1;
  for (const Vec3& p : cloud.position) {
    ASSERT_EQ(p.z, 0.0);
    xmin = std::min(xmin, p.x);
    ymin = std::min(ymin, p.y);
  }
  EXPECT_NEAR(xmin, 0.5e-3, 1e-15);
  EXPECT_NEAR(ymin, 0.5e-3, 1e-15);
  EXPECT_NEAR(area_of(cloud, h), 0.03 * 0.02, 1e-10 * 0.03 * 0.02);
  EXPECT_NEAR(r.volume(), 0.03 * 0.02, 1e-18);
}

TEST(Geometry2D, CurvedAndPolygonalAreas) {
  // About 40 nodes across each shape; the area from the node volumes within 2% of the exact one.
  const double h = 1e-3, R = 0.02, dx = 2 * R / 40;
  struct Case {
    const char* name;
    std::shared_ptr<Shape> shape;
    double area;
  };
  const Case cases[] = {
      {"disk", std::make_shared<Disk>(0.001, -0.002, R, 0.0), kPi * R * R},
      {"annulus", std::make_shared<Disk>(0.0, 0.0, R, 0.5 * R), 0},
      {"half_disk up", std::make_shared<HalfDisk>(0.0, 0.0, R, 0.0, 1.0), 0.5 * kPi * R * R},
      {"half_disk tilted", std::make_shared<HalfDisk>(0.003, 0.0, R, 1.0, 1.0), 0.5 * kPi * R * R},
      {"triangle",
       std::make_shared<Polygon>(
           std::vector<std::pair<double, double>>{{0, 0}, {0.04, 0}, {0, 0.03}}),
       0.5 * 0.04 * 0.03},
      {"L-shape",
       std::make_shared<Polygon>(std::vector<std::pair<double, double>>{
           {0, 0}, {0.04, 0}, {0.04, 0.01}, {0.01, 0.01}, {0.01, 0.04}, {0, 0.04}}),
       0.04 * 0.01 + 0.01 * 0.03},
  };
  for (const Case& c : cases) {
    const double exact = c.area > 0 ? c.area : kPi * (R * R - 0.25 * R * R);  // annulus
    const auto cloud = fill_lattice(*c.shape, dx, h);
    const double area = area_of(cloud, h);
    std::printf("2D %-16s: %zu nodes, area from node volumes / exact - 1 = %+.4f\n", c.name,
                cloud.position.size(), area / exact - 1);
    EXPECT_NEAR(area / exact, 1.0, 0.02) << c.name;
    EXPECT_NEAR(c.shape->volume(), exact, 1e-12 * exact) << c.name;
    for (const Vec3& p : cloud.position) {
      ASSERT_EQ(p.z, 0.0) << c.name;
      ASSERT_TRUE(c.shape->contains(p, 1e-9 * dx)) << c.name;
    }
  }
}

TEST(Geometry2D, JitterStaysInThePlane) {
  auto deck = [](double jitter) {
    return "discretization: {spacing: 1.0e-3, dimension: 2, thickness: 1.0e-3, jitter: " +
           std::to_string(jitter) +
           "}\n"
           "blocks: [{name: d, material: m, shape: {disk: {center: [0, 0], radius: 0.01}}}]\n"
           "materials: {m: {model: pmb, density: 1000, youngs_modulus: 1e9}}\n"
           "solver: {final_time: 1.0e-6}\n";
  };
  auto plain = test::problem_from_yaml(deck(0));
  auto jittered = test::problem_from_yaml(deck(0.2));
  const Model& a = plain->model;
  const Model& b = jittered->model;
  ASSERT_EQ(a.num_nodes, b.num_nodes);
  // Match nodes by generation id (the Morton order may differ once positions move).
  std::vector<std::size_t> at(a.num_nodes);
  for (std::size_t i = 0; i < a.num_nodes; ++i) at[static_cast<std::size_t>(a.id[i])] = i;
  double moved = 0;
  for (std::size_t i = 0; i < b.num_nodes; ++i) {
    ASSERT_EQ(b.x[3 * i + 2], 0.0);
    ASSERT_EQ(a.x[3 * i + 2], 0.0);
    const std::size_t j = at[static_cast<std::size_t>(b.id[i])];
    for (int d = 0; d < 2; ++d) {
      const double delta = std::abs(b.x[3 * i + d] - a.x[3 * j + d]);
      ASSERT_LE(delta, 0.2e-3 * (1 + 1e-9));
      moved = std::max(moved, delta);
    }
  }
  EXPECT_GT(moved, 0.1e-3);  // the jitter did move nodes in x and y
}

TEST(Geometry2D, PrecrackSegmentCutsCrossingBonds) {
  // A 10 x 10 plate with a slanted segment across its middle: the cut bonds are exactly those
  // whose reference segment crosses the crack segment (independent 2D intersection test here).
  // Generic end points: no node lies on the crack's line and no bond passes through an end
  // (where the library counts touching as crossing).
  const double sx = 0.00212373, sy = 0.00371931, ex = 0.00787129, ey = 0.00613247;
  const std::string deck =
      "discretization: {spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: 1.0e-3}\n"
      "blocks: [{name: p, material: m, shape: {rectangle: {min: [0, 0], max: [0.01, 0.01]}}}]\n"
      "materials: {m: {model: pmb, density: 1000, youngs_modulus: 1e9}}\n"
      "precracks: [{segment: {start: [0.00212373, 0.00371931], end: [0.00787129, 0.00613247]}}]\n"
      "solver: {final_time: 1.0e-6}\n";
  auto prob = test::problem_from_yaml(deck);
  const Model& m = prob->model;
  std::size_t cut = 0, crossing = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (auto k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
      const std::size_t j = m.families.neighbor[k];
      const double px = m.x[3 * i], py = m.x[3 * i + 1], qx = m.x[3 * j], qy = m.x[3 * j + 1];
      // Proper crossing (no node lies on the crack line and no bond passes through its ends).
      const bool crosses = orient(sx, sy, ex, ey, px, py) * orient(sx, sy, ex, ey, qx, qy) < 0 &&
                           orient(px, py, qx, qy, sx, sy) * orient(px, py, qx, qy, ex, ey) < 0;
      const bool is_cut = !m.intact[k];
      crossing += crosses ? 1 : 0;
      cut += is_cut ? 1 : 0;
      ASSERT_EQ(is_cut, crosses) << "bond " << i << " -> " << j << " (" << px << ", " << py
                                 << ") - (" << qx << ", " << qy << ")";
      const std::size_t back = test::reverse_bond(m, i, j);
      ASSERT_EQ(m.intact[k], m.intact[back]);
    }
  std::printf("2D pre-crack segment: %zu directed bonds cut of %zu\n", cut, m.num_bonds());
  EXPECT_GT(cut, 50u);
  EXPECT_EQ(cut, crossing);
  EXPECT_EQ(m.precracked_bonds, cut);
}

TEST(Geometry2D, DeckErrors) {
  const std::string tail =
      "materials: {m: {model: pmb, density: 1000, youngs_modulus: 1e9}}\n"
      "solver: {final_time: 1.0e-6}\n";
  // A solid in a 2D model: the error names the shape and offers the plane shapes.
  const std::string box = deck_error(
      "discretization: {spacing: 1.0e-3, dimension: 2, thickness: 1.0e-3}\n"
      "blocks: [{name: p, material: m, shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, "
      "0.01]}}}]\n" +
      tail);
  std::printf("box in 2D: %s\n", box.c_str());
  EXPECT_NE(box.find("'box'"), std::string::npos) << box;
  EXPECT_NE(box.find("rectangle"), std::string::npos) << box;
  // The same in a node set, and a plane shape in a 3D model.
  const std::string set_box = deck_error(
      "discretization: {spacing: 1.0e-3, dimension: 2, thickness: 1.0e-3}\n"
      "blocks: [{name: p, material: m, shape: {rectangle: {min: [0, 0], max: [0.01, 0.01]}}}]\n"
      "node_sets: {edge: {box: {min: [0, 0, 0], max: [0.001, 0.01, 0]}}}\n" +
      tail);
  EXPECT_NE(set_box.find("'node_sets.edge.box'"), std::string::npos) << set_box;
  EXPECT_NE(set_box.find("rectangle"), std::string::npos) << set_box;
  const std::string disk3 = deck_error(
      "discretization: {spacing: 1.0e-3}\n"
      "blocks: [{name: p, material: m, shape: {disk: {center: [0, 0], radius: 0.01}}}]\n" +
      tail);
  EXPECT_NE(disk3.find("'disk' is a 2D shape"), std::string::npos) << disk3;
  EXPECT_NE(disk3.find("box"), std::string::npos) << disk3;
  // dimension 2 needs a thickness.
  const std::string thick = deck_error(
      "discretization: {spacing: 1.0e-3, dimension: 2}\n"
      "blocks: [{name: p, material: m, shape: {rectangle: {min: [0, 0], max: [0.01, 0.01]}}}]\n" +
      tail);
  std::printf("2D without thickness: %s\n", thick.c_str());
  EXPECT_NE(thick.find("thickness"), std::string::npos) << thick;
  // And the good 2D deck parses (the two errors above are about what was changed).
  EXPECT_EQ(deck_error("discretization: {spacing: 1.0e-3, dimension: 2, thickness: 1.0e-3}\n"
                       "blocks: [{name: p, material: m, shape: {rectangle: {min: [0, 0], max: "
                       "[0.01, 0.01]}}}]\n" +
                       tail),
            "");
}
