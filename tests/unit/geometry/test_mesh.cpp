// Nodes from finite-element meshes (geometry/mesh.hpp): meshes made here by the Gmsh API (a box
// and a cylinder of tets, boxes of hexes, hexes distorted inside a box), their volumes and
// centroids against the geometry's, groups and mesh sets, the Abaqus .inp that Gmsh writes of
// the same mesh, and the refusals of bad meshes. The tests that need Gmsh skip without it.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../../support.hpp"
#include "mesh_bar.hpp"
#include "peridot/core/error.hpp"
#include "peridot/geometry/mesh.hpp"

#ifdef PERIDOT_HAVE_GMSH
#include <gmsh.h>
#endif

namespace peridot {
namespace {

namespace fs = std::filesystem;
using geometry::MeshNodes;
using geometry::read_mesh;

const SourceLoc kMeshKey{"deck.yaml", 3, 5, "blocks.b.nodes.mesh"};
const SourceLoc kGroupKey{"deck.yaml", 3, 20, "blocks.b.nodes.group"};

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("peridot_mesh_" + name);
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string error_of(const std::string& path, const std::string& group = "",
                     const std::vector<std::string>& sets = {}) {
  try {
    (void)read_mesh(path, group, sets, kMeshKey, kGroupKey);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

double total_volume(const MeshNodes& m) {
  double v = 0;
  for (double x : m.cloud.volume) v += x;
  return v;
}

Vec3 first_moment(const MeshNodes& m) {
  Vec3 s{0, 0, 0};
  for (std::size_t i = 0; i < m.cloud.volume.size(); ++i)
    s = s + m.cloud.volume[i] * m.cloud.position[i];
  return s;
}

// ---- element geometry, without any mesh file ----

// The trilinear map of a hex (nodes p, the Gmsh/Abaqus order) at reference point r in [-1, 1]^3.
Vec3 trilinear(const Vec3 (&p)[8], const double (&r)[3]) {
  static constexpr int kCorner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                        {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  Vec3 x{0, 0, 0};
  for (int i = 0; i < 8; ++i)
    x = x +
        ((1 + kCorner[i][0] * r[0]) * (1 + kCorner[i][1] * r[1]) * (1 + kCorner[i][2] * r[2]) / 8) *
            p[i];
  return x;
}

// A warped hex: a unit cube whose nodes move by up to 0.3 in every direction (faces not plane).
void warped_hex(Vec3 (&p)[8], unsigned seed) {
  static constexpr double kUnit[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> jiggle(-0.3, 0.3);
  for (int i = 0; i < 8; ++i)
    p[i] = {kUnit[i][0] + jiggle(gen), kUnit[i][1] + jiggle(gen), kUnit[i][2] + jiggle(gen)};
}

TEST(Mesh, HexVolumeAndCentroidAreExactForAWarpedHex) {
  // Independent reference: a 6-point Gauss rule per direction (exact to degree 11) of det J and
  // x det J, the Jacobian by central differences of the map (exact: the map is linear in each
  // coordinate). And the same hex cut in two halves along a reference plane (each half is a
  // trilinear hex again): their volumes must add up, which the centre rule |det J(0)| 8 fails.
  static constexpr double kX[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                                   0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
  static constexpr double kW[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                   0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Vec3 p[8];
    warped_hex(p, seed);
    double volume = 0;
    Vec3 moment{0, 0, 0};
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        for (int c = 0; c < 6; ++c) {
          const double r[3] = {kX[a], kX[b], kX[c]};
          Vec3 d[3];
          for (int k = 0; k < 3; ++k) {
            double lo[3] = {r[0], r[1], r[2]}, hi[3] = {r[0], r[1], r[2]};
            lo[k] -= 0.5;
            hi[k] += 0.5;
            d[k] = trilinear(p, hi) - trilinear(p, lo);
          }
          const double det = dot(d[0], cross(d[1], d[2])) * kW[a] * kW[b] * kW[c];
          volume += det;
          moment = moment + det * trilinear(p, r);
        }
    const geometry::ElementGeometry g = geometry::hex_geometry(p);
    EXPECT_NEAR(g.volume, volume, 1e-13) << "seed " << seed;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(g.centroid[d], moment[d] / volume, 1e-13);

    // The halves ζ < 0 and ζ > 0.
    Vec3 low[8], high[8];
    for (int i = 0; i < 4; ++i) {
      const double r0[3] = {i == 1 || i == 2 ? 1.0 : -1.0, i >= 2 ? 1.0 : -1.0, 0.0};
      const Vec3 mid = trilinear(p, r0);
      low[i] = p[i];
      low[i + 4] = mid;
      high[i] = mid;
      high[i + 4] = p[i + 4];
    }
    const auto gl = geometry::hex_geometry(low), gh = geometry::hex_geometry(high);
    EXPECT_NEAR(gl.volume + gh.volume, g.volume, 1e-14);
    // The element is warped enough that the centre rule is wrong by far more than that.
    Vec3 d[3];
    for (int k = 0; k < 3; ++k) {
      double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
      lo[k] = -0.5;
      hi[k] = 0.5;
      d[k] = trilinear(p, hi) - trilinear(p, lo);
    }
    EXPECT_GT(std::abs(dot(d[0], cross(d[1], d[2])) - g.volume), 1e-4) << "seed " << seed;
  }
}

TEST(Mesh, TetVolumeIsASixthOfItsTripleProduct) {
  const Vec3 p[4] = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}};
  const auto g = geometry::tet_geometry(p);
  EXPECT_DOUBLE_EQ(g.volume, 4.0);
  EXPECT_DOUBLE_EQ(g.centroid.x, 0.5);
  EXPECT_DOUBLE_EQ(g.centroid.y, 0.75);
  EXPECT_DOUBLE_EQ(g.centroid.z, 1.0);
  const Vec3 q[4] = {p[0], p[2], p[1], p[3]};  // inverted
  EXPECT_DOUBLE_EQ(geometry::tet_geometry(q).volume, -4.0);
}

// ---- Abaqus .inp, written here ----

// Two unit hexes side by side (x in [0, 1] and [1, 2]) and a face element on x = 0; sets.
const char* kTwoHexes =
    "*HEADING\n two hexes\n** a comment\n*NODE, NSET=ALLNODES\n"
    "1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n6, 1, 0, 1\n7, 1, 1, 1\n"
    "8, 0, 1, 1\n9, 2, 0, 0\n10, 2, 1, 0\n11, 2, 0, 1\n12, 2, 1, 1\n"
    "*ELEMENT, TYPE=C3D8R, ELSET=Left\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
    "*Element, type=C3D8\n2, 2, 9, 10, 3,\n 6, 11, 12, 7\n"
    "*ELEMENT, TYPE=S4R, ELSET=FACE\n10, 1, 4, 8, 5\n"
    "*ELSET, ELSET=RIGHT\n2\n*ELSET, ELSET=BOTH, GENERATE\n1, 2, 1\n"
    "*NSET, NSET=FAR\n11, 12\n*MATERIAL, NAME=STEEL\n*ELASTIC\n200e9, 0.3\n";

TEST(Mesh, InpHexesGroupsAndSets) {
  const fs::path path = scratch("inp") / "two.inp";
  write_file(path, kTwoHexes);
  const MeshNodes all =
      read_mesh(path.string(), "", {"far", "Face", "left", "allnodes"}, kMeshKey, kGroupKey);
  ASSERT_EQ(all.cloud.position.size(), 2u);
  EXPECT_DOUBLE_EQ(all.cloud.volume[0], 1.0);
  EXPECT_DOUBLE_EQ(all.cloud.volume[1], 1.0);
  EXPECT_DOUBLE_EQ(all.cloud.position[0].x, 0.5);
  EXPECT_DOUBLE_EQ(all.cloud.position[1].x, 1.5);
  EXPECT_EQ(all.cloud.line, (std::vector<std::int64_t>{18, 20}));  // each element's line
  // Names are case-insensitive; an NSET and a face set select the elements touching them, an
  // element set its own elements.
  EXPECT_EQ(all.set_found, (std::vector<bool>{true, true, true, true}));
  EXPECT_EQ(all.set_nodes[0], (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(all.set_nodes[1], (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(all.set_nodes[2], (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(all.set_nodes[3], (std::vector<std::uint32_t>{0, 1}));
  const MeshNodes right = read_mesh(path.string(), "right", {"nope"}, kMeshKey, kGroupKey);
  ASSERT_EQ(right.cloud.position.size(), 1u);
  EXPECT_DOUBLE_EQ(right.cloud.position[0].x, 1.5);
  EXPECT_EQ(right.set_found, std::vector<bool>{false});
  EXPECT_EQ(read_mesh(path.string(), "BOTH", {}, kMeshKey, kGroupKey).cloud.volume.size(), 2u);
}

TEST(Mesh, InpRefusals) {
  const fs::path dir = scratch("inp_bad");
  auto refused = [&](const std::string& name, const std::string& text, const std::string& group,
                     const std::vector<std::string>& says) {
    const fs::path path = dir / (name + ".inp");
    write_file(path, text);
    const std::string e = error_of(path.string(), group);
    for (const auto& s : says) EXPECT_NE(e.find(s), std::string::npos) << name << ": " << e;
  };
  const std::string nodes = "*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,0,0,1\n5,1,1,1\n";
  refused("group", kTwoHexes, "middle",
          {"blocks.b.nodes.group", "no element or node set named 'middle'", "Left, RIGHT, BOTH"});
  refused("face-group", kTwoHexes, "face", {"holds no solid element", "mesh_set"});
  refused("flat", nodes + "6, 1, 1, 0\n*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n2, 1, 2, 3, 6\n", "",
          {"flat.inp:10:1: error: 'blocks.b.nodes.mesh'", "element 2 (C3D4) is degenerate"});
  refused("inverted", nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 3, 2, 4\n", "",
          {"inverted.inp:8:1:", "wrong order"});
  refused("quadratic", nodes + "*ELEMENT, TYPE=C3D10\n1, 1, 2, 3, 4, 1, 2, 3, 4, 5, 5\n", "",
          {"inp:8:1:", "type 'C3D10'", "only linear solids"});
  refused("shells", nodes + "*ELEMENT, TYPE=S3\n1, 1, 2, 3\n", "",
          {"has no solid element", "1 of type 'S3'"});
  refused("part", "*PART, NAME=P\n" + nodes, "", {"part.inp:1:1:", "*PART is not read"});
  refused("undefined-node", nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 9\n", "",
          {"inp:8:1:", "names node 9, which is not defined"});
  refused("node-word", "*NODE\n1, 0, zero, 0\n", "", {"inp:2:1:", "'zero' is not a finite"});
  refused("nodes-short", nodes + "*ELEMENT, TYPE=C3D8\n1, 1, 2, 3, 4\n", "",
          {"inp:8:1:", "expected the element number and 8 node numbers"});
  refused("elset-undefined", nodes + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n*ELSET, ELSET=E\n1, 7\n",
          "", {"inp:10:1:", "element 7 is not defined"});
  refused("no-type", nodes + "*ELEMENT\n1, 1, 2, 3, 4\n", "", {"inp:7:1:", "needs TYPE="});
  refused("data-first", "1, 0, 0, 0\n", "", {"inp:1:1:", "a data line before any keyword"});
  EXPECT_NE(error_of((dir / "absent.inp").string()).find("does not exist"), std::string::npos);
  EXPECT_NE(error_of((dir / "part.stl").string()).find("expected a Gmsh .msh or an Abaqus .inp"),
            std::string::npos);
}

// ---- meshes made by Gmsh ----

#ifdef PERIDOT_HAVE_GMSH
// A Gmsh session for making a mesh (OpenMP's thread count restored after, as read_mesh does).
class Gmsh {
 public:
  explicit Gmsh(const std::string& model) : threads_(omp_get_max_threads()) {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::model::add(model);
  }
  ~Gmsh() {
    gmsh::finalize();
    omp_set_num_threads(threads_);
  }
  // A named physical group of the entities of dimension dim in the box [lo, hi] (padded).
  static void group(int dim, const std::string& name, Vec3 lo, Vec3 hi) {
    gmsh::vectorpair found;
    const double e = 1e-5;  // OpenCASCADE pads its bounding boxes by its tolerance
    gmsh::model::getEntitiesInBoundingBox(lo.x - e, lo.y - e, lo.z - e, hi.x + e, hi.y + e,
                                          hi.z + e, found, dim);
    std::vector<int> tags;
    for (const auto& [d, t] : found) tags.push_back(t);
    ASSERT_FALSE(tags.empty()) << name;
    gmsh::model::setPhysicalName(dim, gmsh::model::addPhysicalGroup(dim, tags), name);
  }
  // Transfinite hexes: n cells along each curve of length L (n = round(L / h)).
  static void hexes(double h) {
    gmsh::vectorpair curves, surfaces, volumes;
    gmsh::model::getEntities(curves, 1);
    for (const auto& [d, t] : curves) {
      double x0, y0, z0, x1, y1, z1;
      gmsh::model::getBoundingBox(1, t, x0, y0, z0, x1, y1, z1);
      const double length = std::max({x1 - x0, y1 - y0, z1 - z0});
      gmsh::model::mesh::setTransfiniteCurve(t, static_cast<int>(std::lround(length / h)) + 1);
    }
    gmsh::model::getEntities(surfaces, 2);
    for (const auto& [d, t] : surfaces) {
      gmsh::model::mesh::setTransfiniteSurface(t);
      gmsh::model::mesh::setRecombine(2, t);
    }
    gmsh::model::getEntities(volumes, 3);
    for (const auto& [d, t] : volumes) gmsh::model::mesh::setTransfiniteVolume(t);
  }
  static void write(const fs::path& msh, const fs::path& inp = {}) {
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::write(msh.string());
    if (!inp.empty()) {
      gmsh::option::setNumber("Mesh.SaveGroupsOfNodes", 1);
      gmsh::write(inp.string());
    }
  }

 private:
  int threads_;
};

// The volume a closed surface of triangles encloses (divergence theorem), from Gmsh's boundary
// triangles of the volume mesh: independent of the tets.
double enclosed_volume(const fs::path& msh) {
  Gmsh g("check");
  gmsh::open(msh.string());
  std::vector<std::size_t> tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(tags, coord, param, -1, -1, false, false);
  std::map<std::size_t, Vec3> at;
  for (std::size_t k = 0; k < tags.size(); ++k)
    at[tags[k]] = {coord[3 * k], coord[3 * k + 1], coord[3 * k + 2]};
  // Each triangle of the tets' faces that belongs to one tet only, oriented outwards.
  std::map<std::array<std::size_t, 3>, std::pair<int, std::array<std::size_t, 3>>> faces;
  std::vector<std::size_t> etags, ntags;
  gmsh::model::mesh::getElementsByType(4, etags, ntags);
  static constexpr int kFace[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (std::size_t e = 0; e < etags.size(); ++e)
    for (const auto& f : kFace) {
      std::array<std::size_t, 3> tri = {ntags[4 * e + f[0]], ntags[4 * e + f[1]],
                                        ntags[4 * e + f[2]]};
      auto key = tri;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = tri;
    }
  double v = 0;
  for (const auto& [key, entry] : faces)
    if (entry.first == 1)
      v += dot(at[entry.second[0]], cross(at[entry.second[1]], at[entry.second[2]])) / 6;
  return v;
}

TEST(Mesh, GmshTetBoxVolumesCentroidsSetsAndItsInp) {
  const fs::path dir = scratch("tet_box");
  {
    Gmsh g("box");
    gmsh::model::occ::addBox(0, 0, 0, 1, 2, 3);
    gmsh::model::occ::synchronize();
    Gmsh::group(3, "body", {0, 0, 0}, {1, 2, 3});
    Gmsh::group(2, "top", {0, 0, 3}, {1, 2, 3});
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.35);
    gmsh::model::mesh::generate(3);
    Gmsh::write(dir / "box.msh", dir / "box.inp");
  }
  const MeshNodes m =
      read_mesh((dir / "box.msh").string(), "", {"top", "body"}, kMeshKey, kGroupKey);
  ASSERT_GT(m.cloud.volume.size(), 300u);
  EXPECT_NEAR(total_volume(m), 6.0, 6.0 * 1e-12);
  const Vec3 c = (1.0 / total_volume(m)) * first_moment(m);
  EXPECT_NEAR(c.x, 0.5, 1e-12);
  EXPECT_NEAR(c.y, 1.0, 1e-12);
  EXPECT_NEAR(c.z, 1.5, 1e-12);
  for (const Vec3& p : m.cloud.position) {
    EXPECT_GT(p.x, 0);
    EXPECT_LT(p.z, 3);
  }
  EXPECT_TRUE(m.cloud.line.empty());  // an MSH file has no lines to name
  // The set 'top': exactly the tets with a node on z = 3 (checked against Gmsh's own element
  // nodes); 'body', a volume group, is every element.
  EXPECT_EQ(m.set_nodes[1].size(), m.cloud.volume.size());
  {
    Gmsh g("check");
    gmsh::open((dir / "box.msh").string());
    std::size_t touching = 0;
    for (std::size_t i = 0; i < m.element.size(); ++i) {
      int type;
      std::vector<std::size_t> nodes;
      gmsh::model::mesh::getElement(static_cast<std::size_t>(m.element[i]), type, nodes);
      ASSERT_EQ(type, 4);
      bool top = false;
      for (std::size_t n : nodes) {
        std::vector<double> x, u;
        gmsh::model::mesh::getNode(n, x, u);
        top |= std::abs(x[2] - 3) < 1e-12;
      }
      touching += top;
      EXPECT_EQ(top, std::binary_search(m.set_nodes[0].begin(), m.set_nodes[0].end(),
                                        static_cast<std::uint32_t>(i)))
          << "element " << m.element[i];
    }
    EXPECT_EQ(touching, m.set_nodes[0].size());
    EXPECT_GT(touching, 20u);
  }
  // Gmsh's .inp of the same mesh: the same nodes, volumes and sets (as multisets: the
  // numbering differs).
  const MeshNodes a =
      read_mesh((dir / "box.inp").string(), "", {"top", "body"}, kMeshKey, kGroupKey);
  ASSERT_EQ(a.cloud.volume.size(), m.cloud.volume.size());
  auto sorted = [](const MeshNodes& x, const std::vector<std::uint32_t>* only) {
    std::vector<std::array<double, 4>> out;
    for (std::size_t i = 0; i < x.cloud.volume.size(); ++i)
      if (!only || std::binary_search(only->begin(), only->end(), static_cast<std::uint32_t>(i)))
        out.push_back({x.cloud.position[i].x, x.cloud.position[i].y, x.cloud.position[i].z,
                       x.cloud.volume[i]});
    // In the order of the coordinates rounded to 1e-9 (the .inp's are rounded to 14 digits).
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      for (int k = 0; k < 3; ++k) {
        const double ra = std::round(a[k] * 1e9), rb = std::round(b[k] * 1e9);
        if (ra != rb) return ra < rb;
      }
      return false;
    });
    return out;
  };
  // Gmsh writes the .inp coordinates with 14 significant digits.
  const auto sm = sorted(m, nullptr), sa = sorted(a, nullptr);
  for (std::size_t i = 0; i < sm.size(); ++i)
    for (int k = 0; k < 4; ++k) ASSERT_NEAR(sm[i][k], sa[i][k], 1e-12) << i;
  EXPECT_EQ(sorted(m, &m.set_nodes[0]).size(), sorted(a, &a.set_nodes[0]).size());
  const auto tm = sorted(m, &m.set_nodes[0]), ta = sorted(a, &a.set_nodes[0]);
  for (std::size_t i = 0; i < tm.size(); ++i)
    for (int k = 0; k < 4; ++k) ASSERT_NEAR(tm[i][k], ta[i][k], 1e-12) << i;
  EXPECT_EQ(a.set_nodes[1].size(), a.cloud.volume.size());
  // The group 'body' is the whole box; a surface group is no block.
  EXPECT_EQ(
      read_mesh((dir / "box.msh").string(), "body", {}, kMeshKey, kGroupKey).cloud.volume.size(),
      m.cloud.volume.size());
  const std::string e = error_of((dir / "box.msh").string(), "top");
  EXPECT_NE(e.find("deck.yaml:3:20: error: 'blocks.b.nodes.group': the physical group 'top'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("holds no solid element"), std::string::npos) << e;
  const std::string missing = error_of((dir / "box.msh").string(), "plate");
  EXPECT_NE(missing.find("no physical group named 'plate'; its physical groups of solid "
                         "elements: body"),
            std::string::npos)
      << missing;
}

TEST(Mesh, GmshTetCylinderVolumeIsTheMeshsOwn) {
  const fs::path dir = scratch("cylinder");
  {
    Gmsh g("cylinder");
    gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, 2, 0.5);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.15);
    gmsh::model::mesh::generate(3);
    Gmsh::write(dir / "cylinder.msh");
  }
  const MeshNodes m = read_mesh((dir / "cylinder.msh").string(), "", {}, kMeshKey, kGroupKey);
  const double v = total_volume(m), enclosed = enclosed_volume(dir / "cylinder.msh");
  std::printf("cylinder: %zu tets, volume %.15g, enclosed by its boundary %.15g, pi r^2 h %.15g\n",
              m.cloud.volume.size(), v, enclosed, std::numbers::pi * 0.5);
  EXPECT_NEAR(v, enclosed, 1e-9 * enclosed);
  EXPECT_NEAR(v, std::numbers::pi * 0.5, 0.02 * v);  // the polyhedron inside the cylinder
  EXPECT_LT(v, std::numbers::pi * 0.5);
  const Vec3 c = (1.0 / v) * first_moment(m);
  EXPECT_NEAR(c.x, 0, 1e-3);
  EXPECT_NEAR(c.y, 0, 1e-3);
  EXPECT_NEAR(c.z, 1, 1e-3);
}

TEST(Mesh, GmshHexBoxesGroupsAndDistortedHexes) {
  const fs::path dir = scratch("hex");
  std::size_t interior = 0;
  {
    Gmsh g("hexes");
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    gmsh::model::occ::addBox(0, 0, 0, 1, 2, 3, 1);
    gmsh::model::occ::addBox(1, 0, 0, 1, 2, 3, 2);
    gmsh::model::occ::fragment({{3, 1}}, {{3, 2}}, out, map);
    gmsh::model::occ::synchronize();
    Gmsh::group(3, "left", {0, 0, 0}, {1, 2, 3});
    Gmsh::group(3, "right", {1, 0, 0}, {2, 2, 3});
    Gmsh::hexes(0.25);
    gmsh::model::mesh::generate(3);
    Gmsh::write(dir / "hex.msh", dir / "hex.inp");
    // The same mesh with every node inside the box moved by up to 0.3 of a cell, each
    // component: warped hexes, whose faces are no longer plane, tiling the same box.
    std::vector<std::size_t> tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(tags, coord, param, -1, -1, true, false);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> jiggle(-0.3 * 0.25, 0.3 * 0.25);
    for (std::size_t k = 0; k < tags.size(); ++k) {
      double* x = &coord[3 * k];
      const double hi[3] = {2, 2, 3};
      bool inside = true;
      for (int d = 0; d < 3; ++d) inside &= x[d] > 1e-9 && x[d] < hi[d] - 1e-9;
      if (!inside) continue;
      ++interior;
      for (int d = 0; d < 3; ++d) x[d] += jiggle(gen);
      gmsh::model::mesh::setNode(tags[k], {x[0], x[1], x[2]}, {});
    }
    Gmsh::write(dir / "warped.msh");
  }
  ASSERT_GT(interior, 100u);
  const MeshNodes m = read_mesh((dir / "hex.msh").string(), "", {}, kMeshKey, kGroupKey);
  ASSERT_EQ(m.cloud.volume.size(), 2u * 4 * 8 * 12);
  for (double v : m.cloud.volume) EXPECT_NEAR(v, 0.25 * 0.25 * 0.25, 1e-15);
  for (const Vec3& p : m.cloud.position)  // cell centres: odd multiples of 0.125
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(std::fmod(p[d], 0.25), 0.125, 1e-12);
  EXPECT_NEAR(total_volume(m), 12.0, 12.0 * 1e-12);
  const MeshNodes left =
      read_mesh((dir / "hex.msh").string(), "left", {"right"}, kMeshKey, kGroupKey);
  EXPECT_EQ(left.cloud.volume.size(), m.cloud.volume.size() / 2);
  for (const Vec3& p : left.cloud.position) EXPECT_LT(p.x, 1);
  EXPECT_TRUE(left.set_found[0]);
  EXPECT_TRUE(left.set_nodes[0].empty());  // 'right' is elements of the other block
  const MeshNodes a = read_mesh((dir / "hex.inp").string(), "right", {}, kMeshKey, kGroupKey);
  EXPECT_EQ(a.cloud.volume.size(), m.cloud.volume.size() / 2);
  for (const Vec3& p : a.cloud.position) EXPECT_GT(p.x, 1);

  const MeshNodes w = read_mesh((dir / "warped.msh").string(), "", {}, kMeshKey, kGroupKey);
  ASSERT_EQ(w.cloud.volume.size(), m.cloud.volume.size());
  const Vec3 c = first_moment(w);
  std::printf("warped hexes: volume %.15g (box 12), first moment (%.15g, %.15g, %.15g)\n",
              total_volume(w), c.x, c.y, c.z);
  EXPECT_NEAR(total_volume(w), 12.0, 12.0 * 1e-12);
  EXPECT_NEAR(c.x, 12.0 * 1.0, 1e-11);
  EXPECT_NEAR(c.y, 12.0 * 1.0, 1e-11);
  EXPECT_NEAR(c.z, 12.0 * 1.5, 1e-11);
  double spread = 0;
  for (double v : w.cloud.volume) spread = std::max(spread, std::abs(v / (0.25 * 0.25 * 0.25) - 1));
  EXPECT_GT(spread, 0.2);  // the hexes are distorted
}

TEST(Mesh, GmshRefusals) {
  const fs::path dir = scratch("gmsh_bad");
  {
    Gmsh g("quadratic");
    gmsh::model::occ::addBox(0, 0, 0, 1, 1, 1);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.5);
    gmsh::model::mesh::generate(3);
    gmsh::model::mesh::setOrder(2);
    Gmsh::write(dir / "quadratic.msh");
  }
  {
    Gmsh g("surface");
    gmsh::model::occ::addRectangle(0, 0, 0, 1, 1);
    gmsh::model::occ::synchronize();
    gmsh::model::mesh::generate(2);
    Gmsh::write(dir / "surface.msh");
  }
  std::string e = error_of((dir / "quadratic.msh").string());
  EXPECT_NE(e.find("deck.yaml:3:5: error: 'blocks.b.nodes.mesh': element"), std::string::npos) << e;
  EXPECT_NE(e.find("of type 'Tetrahedron 10'"), std::string::npos) << e;
  e = error_of((dir / "surface.msh").string());
  EXPECT_NE(e.find("has no solid element"), std::string::npos) << e;
  EXPECT_NE(e.find("of type 'Triangle 3'"), std::string::npos) << e;
  // A truncated file, a file that is no mesh (Gmsh would run it as a script).
  std::string text;
  {
    std::ifstream in(dir / "quadratic.msh");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  write_file(dir / "truncated.msh", text.substr(0, text.size() / 3));
  e = error_of((dir / "truncated.msh").string());
  EXPECT_NE(e.find("Gmsh cannot read"), std::string::npos) << e;
  write_file(dir / "script.msh", "Point(1) = {0, 0, 0};\n");
  e = error_of((dir / "script.msh").string());
  EXPECT_NE(e.find("is not a Gmsh MSH file"), std::string::npos) << e;
  // Reading leaves OpenMP's thread count as it was.
  omp_set_num_threads(3);
  (void)error_of((dir / "truncated.msh").string());
  EXPECT_EQ(omp_get_max_threads(), 3);
}

// A bar from a mesh of hexes aligned with the lattice runs as the lattice bar does: the same
// nodes, volumes, node set (from the mesh's face group) and, after 100 steps of a stretching
// and bending velocity field with one end held, the same displacements.
TEST(Mesh, HexMeshBarRunsAsTheLatticeBar) {
  const fs::path dir = scratch("bar");
  {
    Gmsh g("bar");
    gmsh::model::occ::addBox(0, 0, 0, 0.03, 0.006, 0.004);
    gmsh::model::occ::synchronize();
    Gmsh::group(3, "bar", {0, 0, 0}, {0.03, 0.006, 0.004});
    Gmsh::group(2, "end", {0, 0, 0}, {0, 0.006, 0.004});
    Gmsh::hexes(1e-3);
    gmsh::model::mesh::generate(3);
    Gmsh::write(dir / "bar.msh", dir / "bar.inp");
  }
  for (const char* file : {"bar.msh", "bar.inp"})
    test::expect_mesh_bar_runs_as_the_lattice_bar(
        fmt::format("{{mesh: {}, group: bar}}", (dir / file).string()), file);
}
#else
TEST(Mesh, GmshMeshes) {
  GTEST_SKIP() << "built without Gmsh (libgmsh-dev)";
}
#endif

}  // namespace
}  // namespace peridot
