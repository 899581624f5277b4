// Exodus II input and output (geometry/exodus_mesh.hpp, output/exodus.hpp): meshes written here
// with the Exodus API (a box of hexes in two element blocks with a node set and a side set, the
// tets Gmsh makes of a box), their node counts, volumes, centroids and sets; the refusals of bad
// files; a bar from an Exodus mesh against the lattice bar; and runs whose Exodus output (one
// process, three ranks) holds exactly the numbers of their .vtu frames and history.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../../regression/binary.hpp"
#include "../../support.hpp"
#include "../geometry/mesh_bar.hpp"
#include "peridot/core/error.hpp"
#include "peridot/geometry/exodus_mesh.hpp"
#include "peridot/post/csv.hpp"
#include "peridot/post/frames.hpp"

#ifdef PERIDOT_HAVE_EXODUS
#include <exodusII.h>

#include "peridot/output/exodus.hpp"
#endif
#ifdef PERIDOT_HAVE_GMSH
#include <gmsh.h>
#endif

namespace peridot {
namespace {

#ifdef PERIDOT_HAVE_EXODUS
namespace fs = std::filesystem;
using geometry::MeshNodes;
using geometry::read_exodus_mesh;

const SourceLoc kFileKey{"deck.yaml", 3, 5, "blocks.b.nodes.exodus"};
const SourceLoc kBlockKey{"deck.yaml", 3, 20, "blocks.b.nodes.block_id"};

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("peridot_exodus_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// An Exodus mesh written with the library: nodes, element blocks, node sets and side sets.
struct ExoBlock {
  int id;
  const char* type;
  int per;
  std::vector<int> conn;  // 1-based
  std::string name;
};
struct ExoSet {
  int id;
  std::vector<int> entries, sides;  // node numbers; or elements and their sides
  std::string name;
};
void write_exodus_mesh(const fs::path& path, const std::vector<std::array<double, 3>>& nodes,
                       const std::vector<ExoBlock>& blocks, const std::vector<ExoSet>& node_sets,
                       const std::vector<ExoSet>& side_sets, int mode = 0) {
  int cpu = sizeof(double), io = sizeof(double);
  const int f = ex_create(path.c_str(), EX_CLOBBER | mode, &cpu, &io);
  ASSERT_GE(f, 0);
  int elems = 0;
  for (const auto& b : blocks) elems += static_cast<int>(b.conn.size()) / b.per;
  ASSERT_EQ(ex_put_init(f, "test", 3, static_cast<int>(nodes.size()), elems,
                        static_cast<int>(blocks.size()), static_cast<int>(node_sets.size()),
                        static_cast<int>(side_sets.size())),
            0);
  std::vector<double> x, y, z;
  for (const auto& p : nodes) {
    x.push_back(p[0]);
    y.push_back(p[1]);
    z.push_back(p[2]);
  }
  ASSERT_EQ(ex_put_coord(f, x.data(), y.data(), z.data()), 0);
  for (const auto& b : blocks) {
    ASSERT_EQ(ex_put_block(f, EX_ELEM_BLOCK, b.id, b.type, static_cast<int>(b.conn.size()) / b.per,
                           b.per, 0, 0, 0),
              0);
    ASSERT_EQ(ex_put_conn(f, EX_ELEM_BLOCK, b.id, b.conn.data(), nullptr, nullptr), 0);
    if (!b.name.empty()) {
      ASSERT_EQ(ex_put_name(f, EX_ELEM_BLOCK, b.id, b.name.c_str()), 0);
    }
  }
  for (const auto& s : node_sets) {
    ASSERT_EQ(ex_put_set_param(f, EX_NODE_SET, s.id, static_cast<int>(s.entries.size()), 0), 0);
    ASSERT_EQ(ex_put_set(f, EX_NODE_SET, s.id, s.entries.data(), nullptr), 0);
    if (!s.name.empty()) {
      ASSERT_EQ(ex_put_name(f, EX_NODE_SET, s.id, s.name.c_str()), 0);
    }
  }
  for (const auto& s : side_sets) {
    ASSERT_EQ(ex_put_set_param(f, EX_SIDE_SET, s.id, static_cast<int>(s.entries.size()), 0), 0);
    ASSERT_EQ(ex_put_set(f, EX_SIDE_SET, s.id, s.entries.data(), s.sides.data()), 0);
    if (!s.name.empty()) {
      ASSERT_EQ(ex_put_name(f, EX_SIDE_SET, s.id, s.name.c_str()), 0);
    }
  }
  ASSERT_EQ(ex_close(f), 0);
}

// A box [0, nx h] x [0, ny h] x [0, nz h] of hexes, split at x = split h into blocks 10 and 20
// (the second named "right"), each interior node moved by `warp` h (faces not plane).
struct HexBox {
  std::vector<std::array<double, 3>> nodes;
  std::vector<ExoBlock> blocks;
  int node(int i, int j, int k) const { return 1 + i + (nx + 1) * (j + (ny + 1) * k); }
  int nx, ny, nz;
};
HexBox hex_box(int nx, int ny, int nz, double h, int split, double warp) {
  HexBox b{{}, {}, nx, ny, nz};
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const bool inside = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
        const double w = inside ? warp * std::sin(1.7 * i + 2.3 * j + 0.9 * k) : 0.0;
        b.nodes.push_back({(i + w) * h, (j - w) * h, (k + 0.5 * w) * h});
      }
  b.blocks = {{10, "HEX8", 8, {}, ""}, {20, "HEX8", 8, {}, "right"}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        auto& c = b.blocks[i < split ? 0 : 1].conn;
        for (const int n : {b.node(i, j, k), b.node(i + 1, j, k), b.node(i + 1, j + 1, k),
                            b.node(i, j + 1, k), b.node(i, j, k + 1), b.node(i + 1, j, k + 1),
                            b.node(i + 1, j + 1, k + 1), b.node(i, j + 1, k + 1)})
          c.push_back(n);
      }
  return b;
}

double total(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

std::string error_of(const std::string& path, std::int64_t block = -1) {
  try {
    (void)read_exodus_mesh(path, block, {}, kFileKey, kBlockKey);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Exodus, HexBoxBlocksNodeSetsAndSideSets) {
  const fs::path dir = scratch("hexbox");
  const double h = 0.5;
  const HexBox box = hex_box(6, 4, 3, h, 4, 0.2);
  // Node set 1 (unnamed: "nodelist_1"): the nodes on x = 0. Side set 7 ("top"): the z+ faces
  // (side 6 of an Exodus hex) of the elements of the top layer.
  ExoSet left{1, {}, {}, ""}, top{7, {}, {}, "top"};
  for (int k = 0; k <= 3; ++k)
    for (int j = 0; j <= 4; ++j) left.entries.push_back(box.node(0, j, k));
  int e = 0;
  std::vector<int> top_elements;
  for (const auto& b : box.blocks)
    for (std::size_t c = 0; c < b.conn.size(); c += 8) {
      ++e;
      if (box.nodes[static_cast<std::size_t>(b.conn[c + 4] - 1)][2] == 3 * h) {
        top.entries.push_back(e);
        top.sides.push_back(6);
        top_elements.push_back(e);
      }
    }
  write_exodus_mesh(dir / "box.g", box.nodes, box.blocks, {left}, {top});
  const MeshNodes m =
      read_exodus_mesh((dir / "box.g").string(), -1, {"nodelist_1", "top", "right", "block_10"},
                       kFileKey, kBlockKey);
  ASSERT_EQ(m.cloud.volume.size(), 6u * 4 * 3);
  // The warp keeps the outer faces: the volume is the box's, the centroid its centre.
  EXPECT_NEAR(total(m.cloud.volume), 3.0 * 2.0 * 1.5, 1e-9);
  Vec3 moment{0, 0, 0};
  for (std::size_t i = 0; i < m.cloud.volume.size(); ++i)
    moment = moment + m.cloud.volume[i] * m.cloud.position[i];
  const Vec3 c = (1.0 / total(m.cloud.volume)) * moment;
  EXPECT_NEAR(c.x, 1.5, 1e-12);
  EXPECT_NEAR(c.y, 1.0, 1e-12);
  EXPECT_NEAR(c.z, 0.75, 1e-12);
  // Each node is its hex's centroid (geometry::hex_geometry of its corners).
  std::size_t i = 0;
  for (const auto& b : box.blocks)
    for (std::size_t k = 0; k < b.conn.size(); k += 8, ++i) {
      Vec3 p[8];
      for (int n = 0; n < 8; ++n) {
        const auto& q = box.nodes[static_cast<std::size_t>(b.conn[k + n] - 1)];
        p[n] = {q[0], q[1], q[2]};
      }
      const auto g = geometry::hex_geometry(p);
      EXPECT_EQ(m.cloud.volume[i], g.volume);
      for (int d = 0; d < 3; ++d) EXPECT_EQ(m.cloud.position[i][d], g.centroid[d]);
      EXPECT_EQ(m.element[i], static_cast<std::int64_t>(i) + 1);
    }
  for (bool f : m.set_found) EXPECT_TRUE(f);
  // nodelist_1: the elements with a node on x = 0 (Peridigm's rule): the i = 0 column.
  ASSERT_EQ(m.set_nodes[0].size(), 4u * 3);
  for (std::uint32_t n : m.set_nodes[0]) EXPECT_LT(m.cloud.position[n].x, h);
  // top: the elements touching the top faces' nodes: the top layer, and none below it (a
  // face's nodes all lie on z = 3 h).
  ASSERT_EQ(m.set_nodes[1].size(), 6u * 4);
  for (std::uint32_t n : m.set_nodes[1]) EXPECT_GT(m.cloud.position[n].z, 2 * h);
  // Element blocks as sets: "right" (block 20, x >= 4 h) and the unnamed block 10.
  EXPECT_EQ(m.set_nodes[2].size(), 2u * 4 * 3);
  EXPECT_EQ(m.set_nodes[3].size(), 4u * 4 * 3);
  for (std::uint32_t n : m.set_nodes[2]) EXPECT_GT(m.cloud.position[n].x, 4 * h - 0.2 * h);
  // block_id 20 alone: its elements; its volume 1 x 2 x 1.5.
  const MeshNodes r =
      read_exodus_mesh((dir / "box.g").string(), 20, {"nodelist_1"}, kFileKey, kBlockKey);
  EXPECT_EQ(r.cloud.volume.size(), 2u * 4 * 3);
  // The warp moves the nodes between the blocks: together they are the box.
  const MeshNodes l = read_exodus_mesh((dir / "box.g").string(), 10, {}, kFileKey, kBlockKey);
  EXPECT_EQ(l.cloud.volume.size(), 4u * 4 * 3);
  EXPECT_NEAR(total(r.cloud.volume) + total(l.cloud.volume), 3.0 * 2.0 * 1.5, 1e-9);
  EXPECT_NEAR(total(r.cloud.volume), 1.0 * 2.0 * 1.5, 0.01);
  EXPECT_TRUE(r.set_nodes[0].empty());  // x = 0 is in block 10
  // The same mesh in netCDF-4 (HDF5) form, as Cubit may write it: the same nodes.
  write_exodus_mesh(dir / "box4.g", box.nodes, box.blocks, {left}, {top}, EX_NETCDF4);
  const MeshNodes m4 =
      read_exodus_mesh((dir / "box4.g").string(), -1, {"nodelist_1", "top"}, kFileKey, kBlockKey);
  EXPECT_EQ(m4.cloud.volume, m.cloud.volume);
  EXPECT_EQ(m4.set_nodes[1], m.set_nodes[1]);
  const std::string none = error_of((dir / "box.g").string(), 30);
  EXPECT_NE(none.find("deck.yaml:3:20: error: 'blocks.b.nodes.block_id': "), std::string::npos)
      << none;
  EXPECT_NE(none.find("has no element block with id 30; its blocks: 10 (block_10), 20 (right)"),
            std::string::npos)
      << none;
}

#ifdef PERIDOT_HAVE_GMSH
TEST(Exodus, GmshTetsOfABoxWrittenAsExodus) {
  const fs::path dir = scratch("tets");
  std::vector<std::array<double, 3>> nodes;
  std::vector<int> conn;
  {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::model::add("box");
    gmsh::model::occ::addBox(0, 0, 0, 1, 2, 3);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.4);
    gmsh::model::mesh::generate(3);
    std::vector<std::size_t> tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(tags, coord, param, -1, -1, false, false);
    std::map<std::size_t, int> index;
    for (std::size_t k = 0; k < tags.size(); ++k) {
      index[tags[k]] = static_cast<int>(k) + 1;
      nodes.push_back({coord[3 * k], coord[3 * k + 1], coord[3 * k + 2]});
    }
    std::vector<std::size_t> etags, ntags;
    gmsh::model::mesh::getElementsByType(4, etags, ntags);  // linear tets
    for (std::size_t n : ntags) conn.push_back(index.at(n));
    gmsh::finalize();
  }
  ASSERT_GT(conn.size() / 4, 200u);
  write_exodus_mesh(dir / "tets.exo", nodes, {{1, "TETRA", 4, conn, "body"}}, {}, {});
  const MeshNodes m = read_exodus_mesh((dir / "tets.exo").string(), 1, {}, kFileKey, kBlockKey);
  ASSERT_EQ(m.cloud.volume.size(), conn.size() / 4);
  EXPECT_NEAR(total(m.cloud.volume), 6.0, 1e-9);
  Vec3 moment{0, 0, 0};
  for (std::size_t i = 0; i < m.cloud.volume.size(); ++i) {
    moment = moment + m.cloud.volume[i] * m.cloud.position[i];
    // A tet's node is the mean of its corners.
    Vec3 mean{0, 0, 0};
    for (int k = 0; k < 4; ++k) {
      const auto& q = nodes[static_cast<std::size_t>(conn[4 * i + k] - 1)];
      mean = mean + 0.25 * Vec3{q[0], q[1], q[2]};
    }
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(m.cloud.position[i][d], mean[d], 1e-15);
  }
  const Vec3 c = (1.0 / total(m.cloud.volume)) * moment;
  EXPECT_NEAR(c.x, 0.5, 1e-12);
  EXPECT_NEAR(c.y, 1.0, 1e-12);
  EXPECT_NEAR(c.z, 1.5, 1e-12);
}
#endif

TEST(Exodus, Refusals) {
  const fs::path dir = scratch("refusals");
  // Missing.
  std::string e = error_of((dir / "none.g").string());
  EXPECT_NE(e.find("deck.yaml:3:5: error: 'blocks.b.nodes.exodus': the Exodus file"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  // Garbage bytes; a netCDF header followed by garbage.
  std::ofstream(dir / "garbage.g", std::ios::binary) << "\x13\x37garbage, not a mesh\n";
  e = error_of((dir / "garbage.g").string());
  EXPECT_NE(e.find("garbage.g' is not an Exodus II file: it is no netCDF file"), std::string::npos)
      << e;
  std::ofstream(dir / "cut.g", std::ios::binary) << "CDF\x01 and then nothing that netCDF reads";
  e = error_of((dir / "cut.g").string());
  EXPECT_NE(e.find("cut.g' is not an Exodus II file that can be read: netCDF cannot open it"),
            std::string::npos)
      << e;
  // Only shells: no element of a supported type.
  const std::vector<std::array<double, 3>> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  write_exodus_mesh(dir / "shell.g", quad, {{1, "SHELL4", 4, {1, 2, 3, 4}, ""}}, {}, {});
  e = error_of((dir / "shell.g").string());
  EXPECT_NE(e.find("has no solid element (4-node tetrahedra, 8-node hexahedra) to make nodes "
                   "of; its elements: 1 of type 'SHELL4 (element block 1)'"),
            std::string::npos)
      << e;
  // A 20-node hex is a solid Peridot does not read (Peridigm would drop its side nodes).
  HexBox one = hex_box(1, 1, 1, 1.0, 1, 0.0);
  std::vector<int> conn20 = one.blocks[0].conn;
  for (int k = 0; k < 12; ++k) {
    one.nodes.push_back({0.5, 0.5, 0.5 + 0.01 * k});
    conn20.push_back(static_cast<int>(one.nodes.size()));
  }
  write_exodus_mesh(dir / "hex20.g", one.nodes, {{1, "HEX20", 20, conn20, ""}}, {}, {});
  e = error_of((dir / "hex20.g").string());
  EXPECT_NE(e.find("hex20.g' is of type 'HEX20 (20 nodes, element block 1)'"), std::string::npos)
      << e;
  EXPECT_NE(e.find("only linear solids are read"), std::string::npos) << e;
  // Spheres without the volume attribute.
  write_exodus_mesh(dir / "spheres.g", quad, {{1, "SPHERE", 1, {1, 2, 3, 4}, ""}}, {}, {});
  e = error_of((dir / "spheres.g").string());
  EXPECT_NE(e.find("the SPHERE elements of element block 1 have 0 attribute(s); their volume is "
                   "read from the second (radius, volume)"),
            std::string::npos)
      << e;
  // The whole run refuses with exit status 2 and the file's name.
  const fs::path deck = dir / "deck.yaml";
  std::ofstream(deck) << "discretization: {spacing: 1.0, horizon_factor: 3.015}\n"
                         "materials: {m: {model: pmb, density: 1000, youngs_modulus: 1.0e9}}\n"
                         "blocks: [{name: b, material: m, nodes: {exodus: garbage.g}}]\n"
                         "solver: {steps: 1, time_step: 1.0e-8}\n";
  const std::string cmd = std::string(PERIDOT_BINARY) + " run " + deck.string() + " -o " +
                          (dir / "out").string() + " -q > " + (dir / "log").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream log(dir / "log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("garbage.g' is not an Exodus II file"), std::string::npos) << text;
}

TEST(Exodus, HexMeshBarRunsAsTheLatticeBar) {
  const fs::path dir = scratch("bar");
  const double h = 1e-3;
  const HexBox bar = hex_box(30, 6, 4, h, 30, 0.0);
  ExoSet end{3, {}, {}, "end"};
  for (int k = 0; k <= 4; ++k)
    for (int j = 0; j <= 6; ++j) end.entries.push_back(bar.node(0, j, k));
  write_exodus_mesh(dir / "bar.g", bar.nodes, {bar.blocks[0]}, {end}, {});
  test::expect_mesh_bar_runs_as_the_lattice_bar(
      fmt::format("{{exodus: {}, block_id: 10}}", (dir / "bar.g").string()), "bar.g");
}

// ---- output ----

const char* kRunDeck = R"yaml(discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: glass, shape: {box: {min: [0, 0, 0], max: [0.010, 0.008, 0.003]}}}
  - {name: striker, material: soft, shape: {box: {min: [0.004, 0.008, 0], max: [0.006, 0.010, 0.003]}}}
materials:
  glass: {model: lps, density: 2440, youngs_modulus: 72.0e9, poissons_ratio: 0.25, failure: {critical_stretch: 0.002}}
  soft: {model: pmb, density: 1000, youngs_modulus: 1.0e9}
precracks:
  - {rectangle: {corner: [0, 0.004, -1], edge1: [0.004, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "6e3*(y-0.004)", 0]}
node_sets: {bottom_edge_of_the_glass_plate_nodes: {block: plate, box: {min: [-1, -1, -1], max: [1, 0.0011, 1]}}}
solver: {steps: 30, time_step: 2.0e-8}
output: {format: [vtu, exodus], fields: {every: 10}, history: {every: 5}}
)yaml";

// Every frame's arrays and the history row of its step against the Exodus file(s): equal as
// doubles, bit for bit. A distributed run's files hold each rank's nodes in the order of its
// .vtu piece.
void expect_exodus_equals_frames(const fs::path& out, int ranks) {
  const auto frames = post::read_pvd(out);
  ASSERT_EQ(frames.size(), 4u);  // steps 0, 10, 20, 30
  const post::NumericCsv history = post::read_numeric_csv(out / "history.csv", "history.csv");
  std::vector<output::ExodusResults> files;
  for (int r = 0; r < ranks; ++r) {
    const fs::path p = output::exodus_rank_path(out / "fields.e", r, ranks);
    ASSERT_TRUE(fs::exists(p)) << p;
    files.push_back(output::read_exodus_results(p));
  }
  if (ranks == 3) {
    EXPECT_EQ(output::exodus_rank_path(out / "fields.e", 2, 3), out / "fields.e.3.2");
  }
  for (const auto& f : files) {
    ASSERT_EQ(f.times.size(), frames.size());
    EXPECT_EQ(f.global_names, history.header);  // names past Exodus's 32 characters kept
    ASSERT_NE(std::find(f.global_names.begin(), f.global_names.end(),
                        "bottom_edge_of_the_glass_plate_nodes_force_x"),
              f.global_names.end());
    ASSERT_EQ(f.blocks.size(), 2u);
    EXPECT_EQ(f.blocks[0].name, "plate");
    for (const auto& b : f.blocks) {
      if (b.count == 0) continue;  // the library writes an empty block's type as NULL
      EXPECT_EQ(b.type, "SPHERE");
      EXPECT_EQ(b.attribute_names, (std::vector<std::string>{"radius", "volume"}));
    }
  }
  for (std::size_t s = 0; s < frames.size(); ++s) {
    const post::Frame frame = post::read_frame(frames[s].file);
    std::size_t offset = 0;  // the rank's first node in the frame (pieces in rank order)
    for (const auto& f : files) {
      EXPECT_EQ(f.times[s], frames[s].time);
      for (std::size_t i = 0; i < f.num_nodes; ++i) {
        ASSERT_EQ(f.x[i], frame.points[3 * (offset + i)]);
        ASSERT_EQ(f.z[i], frame.points[3 * (offset + i) + 2]);
      }
      for (const auto& name : frame.names()) {
        const int comps = frame.components(name);
        const std::vector<double> v = frame.doubles(name);
        const auto vars = output::exodus_variable_names(name, comps);
        for (int c = 0; c < comps; ++c) {
          const auto& e = f.nodal_values(s, vars[static_cast<std::size_t>(c)]);
          for (std::size_t i = 0; i < f.num_nodes; ++i)
            ASSERT_EQ(e[i], v[(offset + i) * static_cast<std::size_t>(comps) + c])
                << name << " " << c << " node " << i << " frame " << s;
        }
      }
      // The spheres' volumes are the nodes' volume field.
      const std::vector<double> vol = frame.doubles("volume");
      for (const auto& b : f.blocks)
        for (std::size_t e = 0; e < b.count; ++e)
          ASSERT_EQ(b.attributes[2 * e + 1],
                    vol[offset + static_cast<std::size_t>(b.connectivity[e] - 1)]);
      // The global variables: the history row of the frame's step.
      const double step = f.globals[s][0];
      const auto row = std::find_if(history.rows.begin(), history.rows.end(),
                                    [&](const auto& r) { return r[0] == step; });
      ASSERT_NE(row, history.rows.end()) << "no history row at step " << step;
      for (std::size_t k = 0; k < history.header.size(); ++k)
        EXPECT_EQ(f.globals[s][k], (*row)[k]) << history.header[k];
      offset += f.num_nodes;
    }
    EXPECT_EQ(offset, frame.num_points);
  }
}

int run_deck(const fs::path& dir, const std::string& text, const std::string& prefix,
             const std::string& extra = "") {
  std::ofstream(dir / "deck.yaml") << text;
  const std::string cmd = prefix + std::string(PERIDOT_BINARY) + " run " +
                          (dir / "deck.yaml").string() + " -o " + (dir / "out").string() +
                          " -q --threads 1" + extra + " > " + (dir / "log").string() + " 2>&1";
  return std::system(cmd.c_str());
}

TEST(Exodus, OutputHoldsTheFramesNumbersOnOneProcess) {
  const fs::path dir = scratch("out1");
  ASSERT_EQ(run_deck(dir, kRunDeck, ""), 0);
  expect_exodus_equals_frames(dir / "out", 1);
  // Damage happened, so the comparison saw more than zeros.
  const auto r = output::read_exodus_results(dir / "out" / "fields.e");
  const auto& d = r.nodal_values(3, "damage");
  EXPECT_GT(*std::max_element(d.begin(), d.end()), 0.1);
  EXPECT_EQ(r.node_map.size(), r.num_nodes);
  // The file is a sphere mesh too: read back as nodes (block_id 1, the plate), it gives the
  // plate's nodes, positions and volumes bit for bit; the block names are its sets.
  const MeshNodes m =
      read_exodus_mesh((dir / "out" / "fields.e").string(), 1, {"striker"}, kFileKey, kBlockKey);
  const post::Frame f0 = post::read_frame(post::read_pvd(dir / "out")[0].file);
  const auto block = f0.integers("block");
  const auto volume = f0.doubles("volume");
  std::size_t k = 0;
  for (std::size_t i = 0; i < f0.num_points; ++i) {
    if (block[i] != 0) continue;
    ASSERT_LT(k, m.cloud.volume.size());
    for (int d = 0; d < 3; ++d) EXPECT_EQ(m.cloud.position[k][d], f0.points[3 * i + d]);
    EXPECT_EQ(m.cloud.volume[k], volume[i]);
    ++k;
  }
  EXPECT_EQ(k, m.cloud.volume.size());
  EXPECT_TRUE(m.set_found[0]);
  EXPECT_TRUE(m.set_nodes[0].empty());  // the striker is block 2, not taken
  const MeshNodes all =
      read_exodus_mesh((dir / "out" / "fields.e").string(), -1, {"striker"}, kFileKey, kBlockKey);
  EXPECT_EQ(all.cloud.volume.size(), f0.num_points);
  EXPECT_EQ(all.set_nodes[0].size(),
            static_cast<std::size_t>(std::count(block.begin(), block.end(), 1)));
}

#ifdef PERIDOT_MPIEXEC
TEST(Exodus, OutputHoldsTheFramesNumbersOnThreeRanks) {
  const fs::path dir = scratch("out3");
  // As tests/CMakeLists.txt runs the distributed tests (LeakSanitizer off: Open MPI's own).
  const std::string mpi =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "OMPI_MCA_rmaps_base_oversubscribe=1 ASAN_OPTIONS=detect_leaks=0 " +
      std::string(PERIDOT_MPIEXEC) + " -n 3 ";
  ASSERT_EQ(run_deck(dir, kRunDeck, mpi), 0);
  expect_exodus_equals_frames(dir / "out", 3);
  // Three nodes on five ranks: the ranks without nodes write files without nodes.
  std::ifstream in(fs::path(PERIDOT_SOURCE_DIR) / "tests/mpi/tiny.yaml");
  std::string tiny((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  tiny = test::edit(tiny, "output: {", "output: {format: [vtu, exodus], ");
  const std::string mpi5 = test::edit(mpi, " -n 3 ", " -n 5 ");
  ASSERT_EQ(run_deck(dir, tiny, mpi5), 0);
  std::size_t nodes = 0;
  for (int r = 0; r < 5; ++r) {
    const auto f =
        output::read_exodus_results(output::exodus_rank_path(dir / "out/fields.e", r, 5));
    EXPECT_EQ(f.times.size(), 3u);
    nodes += f.num_nodes;
  }
  EXPECT_EQ(nodes, 3u);
}
#endif

// A quasi-static run with Exodus frames alone: no .vtu frames, a time step per frame at its
// load parameter, the history row of its load step as the global variables, the displacement
// that the reaction columns' node set is held to.
TEST(Exodus, QuasiStaticRunWithExodusFramesAlone) {
  const fs::path dir = scratch("qs");
  std::ifstream in(fs::path(PERIDOT_SOURCE_DIR) / "tests/mpi/quasi_static.yaml");
  std::string deck((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  deck = test::edit(deck, "output: {fields: {every: 2}, history: {every: 1}}",
                    "output: {format: exodus, fields: {every: 2}, history: {every: 1}}");
  ASSERT_EQ(run_deck(dir, deck, ""), 0);
  EXPECT_FALSE(fs::exists(dir / "out" / "fields.pvd"));
  const auto r = output::read_exodus_results(dir / "out" / "fields.e");
  const post::NumericCsv history =
      post::read_numeric_csv(dir / "out" / "history.csv", "history.csv");
  ASSERT_EQ(r.times.size(), 3u);  // load steps 0, 2, 4
  EXPECT_EQ(r.global_names, history.header);
  for (std::size_t s = 0; s < r.times.size(); ++s) {
    EXPECT_EQ(r.globals[s], history.rows[2 * s]);
    EXPECT_EQ(r.times[s], history.rows[2 * s][1]);
  }
  // The right end (x >= 0.0175) moves by 1.2e-4 t in x: 3 x 9 x 4 nodes.
  const auto& ux = r.nodal_values(2, "displacementX");
  std::size_t held = 0;
  for (std::size_t i = 0; i < r.num_nodes; ++i)
    if (r.x[i] >= 0.0175) {
      ++held;
      EXPECT_NEAR(ux[i], 1.2e-4, 1e-18);
    }
  EXPECT_GT(held, 0u);
  EXPECT_EQ(std::find(r.nodal_names.begin(), r.nodal_names.end(), "velocityX"),
            r.nodal_names.end());
}

// A run continued from a checkpoint (after the first run had gone on past it) leaves the
// Exodus file an uninterrupted run writes: the time steps after the checkpoint are dropped and
// written again.
TEST(Exodus, ARestartedRunWritesTheUninterruptedRunsFile) {
  const fs::path dir = scratch("restart");
  const std::string deck =
      test::edit(kRunDeck, "history: {every: 5}}", "history: {every: 5}, checkpoint: {every: 15}}");
  ASSERT_EQ(run_deck(dir, deck, ""), 0);
  const auto whole = output::read_exodus_results(dir / "out" / "fields.e");
  ASSERT_EQ(
      run_deck(dir, deck, "", " --restart " + (dir / "out/checkpoints/step_00000015.h5").string()),
      0);
  const auto again = output::read_exodus_results(dir / "out" / "fields.e");
  ASSERT_EQ(again.times, whole.times);
  EXPECT_EQ(again.nodal, whole.nodal);
  EXPECT_EQ(again.globals, whole.globals);
  EXPECT_EQ(again.x, whole.x);
  EXPECT_EQ(again.node_map, whole.node_map);
  ASSERT_EQ(again.blocks.size(), whole.blocks.size());
  for (std::size_t b = 0; b < whole.blocks.size(); ++b) {
    EXPECT_EQ(again.blocks[b].attributes, whole.blocks[b].attributes);
    EXPECT_EQ(again.blocks[b].connectivity, whole.blocks[b].connectivity);
  }
}

// A run stopped (SIGTERM) between frames writes its checkpoint, then a frame of its step;
// --resume continues from the checkpoint: the Exodus file then holds the uninterrupted run's
// time steps, without the stopped run's extra one, and the same values.
TEST(Exodus, AResumedRunDropsTheStoppedRunsExtraStep) {
  const fs::path dir = scratch("resume");
  const std::string deck = test::edit(test::edit(kRunDeck, "steps: 30", "steps: 4000"),
                                      "fields: {every: 10}", "fields: {every: 500}");
  fs::create_directories(dir / "ref");
  std::ofstream(dir / "deck.yaml") << deck;
  ASSERT_EQ(test::run_peridot({"run", "deck.yaml", "-o", "ref", "-q", "-t", "1"}, dir).status, 0);
  auto p = test::start_peridot({"run", "deck.yaml", "-o", "stopped", "-q", "-t", "1"}, dir, {600});
  for (int k = 0; k < 60000; ++k) {  // stopped once it has written some rows
    std::ifstream h(dir / "stopped" / "history.csv");
    std::string l;
    int rows = 0;
    while (std::getline(h, l)) ++rows;
    if (rows > 40) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(p.pid, SIGTERM);
  const test::Result r1 = test::finish(p);
  ASSERT_EQ(r1.status, 130) << "the run ended before the signal: " << r1.err;
  const auto stopped = output::read_exodus_results(dir / "stopped" / "fields.e");
  const test::Result r2 =
      test::run_peridot({"run", "deck.yaml", "--resume", "stopped", "-q", "-t", "1"}, dir, {600});
  ASSERT_EQ(r2.status, 0) << r2.err;
  const auto whole = output::read_exodus_results(dir / "ref" / "fields.e");
  const auto again = output::read_exodus_results(dir / "stopped" / "fields.e");
  ASSERT_EQ(whole.times.size(), 9u);  // steps 0, 500, ..., 4000
  EXPECT_EQ(again.times, whole.times);
  EXPECT_EQ(again.nodal, whole.nodal);
  EXPECT_EQ(again.globals, whole.globals);
  // The stopped run's file had the extra step of its stop (unless it stopped on a frame step).
  EXPECT_GE(stopped.times.size(), 1u);
}

// A folder's Exodus file of another model is not continued: the resumed run names it.
TEST(Exodus, ResumeRefusesAFileOfOtherNodes) {
  const fs::path dir = scratch("resume_other");
  const std::string deck =
      test::edit(kRunDeck, "history: {every: 5}}", "history: {every: 5}, checkpoint: {every: 15}}");
  ASSERT_EQ(run_deck(dir, deck, ""), 0);
  // The file replaced by another run's (fewer nodes: the striker left out).
  const fs::path other = dir / "other";
  fs::create_directories(other);
  std::string small =
      test::edit(deck,
                 "  - {name: striker, material: soft, shape: {box: {min: [0.004, 0.008, 0], max: "
                 "[0.006, 0.010, 0.003]}}}\n",
                 "");
  std::ofstream(other / "deck.yaml") << small;
  ASSERT_EQ(test::run_peridot({"run", "deck.yaml", "-o", "out", "-q", "-t", "1"}, other).status, 0);
  fs::copy_file(other / "out" / "fields.e", dir / "out" / "fields.e",
                fs::copy_options::overwrite_existing);
  const int status =
      run_deck(dir, deck, "", " --restart " + (dir / "out/checkpoints/step_00000015.h5").string());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  std::ifstream log(dir / "log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("cannot continue the Exodus file"), std::string::npos) << text;
  EXPECT_NE(text.find("are not this run's"), std::string::npos) << text;
}

TEST(Exodus, AWriteThatFailsEndsTheRunNamingTheFile) {
  // A file-size limit that the Exodus file passes and no .vtu frame does (SIGXFSZ ignored: the
  // write then fails with EFBIG, as on a full disk it fails with ENOSPC).
  const fs::path dir = scratch("full");
  const std::string deck = test::edit(kRunDeck, "steps: 30", "steps: 200");
  const int status = run_deck(dir, deck, "trap '' XFSZ; ulimit -f 600; ");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  std::ifstream log(dir / "log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("writing the Exodus file '" + (dir / "out" / "fields.e").string()),
            std::string::npos)
      << text;
  std::ifstream rj(dir / "out" / "run.json");
  const std::string record((std::istreambuf_iterator<char>(rj)), std::istreambuf_iterator<char>());
  EXPECT_NE(record.find("\"status\": \"failed\""), std::string::npos) << record;
  // The time steps before the failed one stay readable.
  const auto r = output::read_exodus_results(dir / "out" / "fields.e");
  EXPECT_GT(r.times.size(), 3u);
}

#else
TEST(Exodus, Meshes) {
  GTEST_SKIP() << "built without Exodus II (libexodusii-dev)";
}
#endif

}  // namespace
}  // namespace peridot
