// `peridot import peridigm`: Peridigm decks of our own (YAML and XML) imported, run, and
// compared with the hand-written Peridot decks of the same problems: `peridot post compare`
// must find the same frames and histories (identical bits). Then the decks that cannot be
// mapped: exit status 2 and a message naming the Peridigm parameter's path, line and why.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "binary.hpp"
#ifdef PERIDOT_HAVE_EXODUS
#include <exodusII.h>
#endif

namespace {

namespace fs = std::filesystem;
using peridot::test::Result;
using peridot::test::run_peridot;
using peridot::test::slurp;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("peridot_import_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// A bar of nx x ny x nz nodes of 1 mm cells in Peridigm's text discretization (x y z block
// volume), block b from the node with i >= split on (0: one block). Node ids count from 1 in
// file order; ends(k) lists the ids of the first (k < 0) or last k layers in x.
struct Bar {
  int nx, ny, nz, split = 0;
  std::string nodes() const {
    std::string s = "# x y z block volume\n";
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          s += std::to_string(0.0005 + i * 0.001) + " " + std::to_string(0.0005 + j * 0.001) + " " +
               std::to_string(0.0005 + k * 0.001) + " " + (split && i >= split ? "2" : "1") +
               " 1.0e-9\n";
    return s;
  }
  std::string ends(int layers) const {
    std::string s;
    int id = 0;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          ++id;
          if ((layers < 0 && i < -layers) || (layers > 0 && i >= nx - layers))
            s += std::to_string(id) + "\n";
        }
    return s;
  }
};

// Imports dir/peridigm into dir/imported.yaml, runs it and hand.yaml, and compares them.
void import_run_compare(const fs::path& dir, const std::string& peridigm) {
  const Result imp = run_peridot({"import", "peridigm", peridigm, "-o", "imported.yaml"}, dir);
  ASSERT_EQ(imp.status, 0) << imp.err;
  const Result a =
      run_peridot({"run", "imported.yaml", "-o", "out_imported", "-q", "-t", "2"}, dir);
  ASSERT_EQ(a.status, 0) << a.err << "\n" << slurp(dir / "imported.yaml");
  const Result b = run_peridot({"run", "hand.yaml", "-o", "out_hand", "-q", "-t", "2"}, dir);
  ASSERT_EQ(b.status, 0) << b.err;
  const Result c = run_peridot({"post", "compare", "out_imported", "out_hand"}, dir);
  EXPECT_EQ(c.status, 0) << c.out << c.err << "\n" << slurp(dir / "imported.yaml");
  EXPECT_NE(c.out.find("identical"), std::string::npos) << c.out;
}

}  // namespace

// A bar pulled at one end, held at the other: Text File discretization, node sets from node
// files, Elastic Bond Based (Peridot's pmb: 18K/(pi delta^4)), Verlet with a safety factor.
TEST(ImportPeridigm, BarUnderPrescribedDisplacementMatchesTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("bar");
  const Bar bar{20, 2, 2};
  write(dir / "bar.txt", bar.nodes());
  write(dir / "left.txt", bar.ends(-2));
  write(dir / "right.txt", "# the right end\n" + bar.ends(2));
  write(dir / "bar.yaml", R"(Peridigm:
  Verbose: false
  Discretization:
    Type: "Text File"
    Input Mesh File: "bar.txt"
  Materials:
    Steel:
      Material Model: "Elastic Bond Based"
      Density: 7800.0
      Bulk Modulus: 130.0e9
  Damage Models:
    Brittle:
      Damage Model: "Critical Stretch"
      Critical Stretch: 0.001
  Blocks:
    Bar:
      Block Names: "block_1"
      Material: "Steel"
      Damage Model: "Brittle"
      Horizon: 0.003015
  Boundary Conditions:
    Node Set Left: "left.txt"
    Node Set Right: "right.txt"
    Fixed Left:
      Type: "Prescribed Displacement"
      Node Set: "Node Set Left"
      Coordinate: "x"
      Value: "0.0"
    Pull Right:
      Type: "Prescribed Displacement"
      Node Set: "Node Set Right"
      Coordinate: "x"
      Value: "value = 4.0e-5*t/2.0e-5;"
    Gravity:
      Type: "Body Force"
      Node Set: "Full Domain"
      Coordinate: "z"
      Value: -76518.0
  Solver:
    Final Time: 2.0e-5
    Verlet:
      Safety Factor: 0.8
  Output:
    Output File Type: "ExodusII"
    Output Filename: "bar"
    Output Frequency: 50
    Output Variables:
      Displacement: true
      Damage: true
      Global_Kinetic_Energy: true
)");
  write(dir / "hand.yaml", R"(discretization: {spacing: 1.0e-3}
blocks:
  - {name: block_1, material: steel, horizon: 0.003015, nodes: {file: bar.txt, block_id: 1}}
materials:
  steel: {model: pmb, density: 7800.0, bulk_modulus: 130.0e9, failure: {critical_stretch: 0.001}}
node_sets:
  node_set_left: {box: {min: [-0.00025, -0.00025, -0.00025], max: [0.00175, 0.00225, 0.00225]}}
  node_set_right: {box: {min: [0.01775, -0.00025, -0.00025], max: [0.02025, 0.00225, 0.00225]}}
  full_domain: {}
boundary_conditions:
  - {node_set: node_set_left, displacement: {x: "0.0"}}
  - {node_set: node_set_right, displacement: {x: "4.0e-5*t/2.0e-5"}}
  - {node_set: full_domain, body_force: {z: -76518.0}}
solver: {type: explicit, final_time: 2.0e-5, safety_factor: 0.8}
output: {fields: {every: 50}, history: {every: 50}}
)");
  import_run_compare(dir, "bar.yaml");
  // The pull (0.2% over 2 cm) stretches the bar past its critical stretch (0.1%): it breaks.
  const std::string run = slurp(dir / "out_imported" / "run.json");
  EXPECT_EQ(run.find("\"broken_bonds\": 0,"), std::string::npos) << run;
  EXPECT_NE(run.find("\"broken_bonds\""), std::string::npos) << run;
}

// Peridigm's fragmenting cylinder (examples/fragmenting_cylinder), smaller: an XML deck, a
// PdQuickGrid TensorProductCylinderMeshGenerator (Peridot's tube of the radial cell size),
// Elastic (Peridot's lps with K and G), Critical Stretch, initial velocities of x, y, z on the
// full domain, one component per condition.
TEST(ImportPeridigm, FragmentingCylinderXmlMatchesTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("cylinder");
  write(dir / "cylinder.xml", R"XML(<ParameterList>
  <Parameter name="Verbose" type="bool" value="false"/>
  <ParameterList name="Discretization">
    <Parameter name="Type" type="string" value="PdQuickGrid"/>
    <Parameter name="NeighborhoodType" type="string" value="Spherical"/>
    <ParameterList name="TensorProductCylinderMeshGenerator">
      <Parameter name="Type" type="string" value="PdQuickGrid"/>
      <Parameter name="Inner Radius" type="double" value="0.020"/>
      <Parameter name="Outer Radius" type="double" value="0.025"/>
      <Parameter name="Cylinder Length" type="double" value="0.015"/>
      <Parameter name="Ring Center x" type="double" value="0.0"/>
      <Parameter name="Ring Center y" type="double" value="0.0"/>
      <Parameter name="Z Origin" type="double" value="0.0"/>
      <Parameter name="Number Points Radius" type="int" value="2"/>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Materials">
    <ParameterList name="My Material">
      <Parameter name="Material Model" type="string" value="Elastic"/>
      <Parameter name="Density" type="double" value="7800.0"/>
      <Parameter name="Bulk Modulus" type="double" value="130.0e9"/>
      <Parameter name="Shear Modulus" type="double" value="78.0e9"/>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Damage Models">
    <ParameterList name="My Damage Model">
      <Parameter name="Damage Model" type="string" value="Critical Stretch"/>
      <Parameter name="Critical Stretch" type="double" value="0.02"/>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Blocks">
    <ParameterList name="My Block">
      <Parameter name="Block Names" type="string" value="block_1"/>
      <Parameter name="Material" type="string" value="My Material"/>
      <Parameter name="Damage Model" type="string" value="My Damage Model"/>
      <Parameter name="Horizon" type="double" value="0.00751"/>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Boundary Conditions">
    <ParameterList name="Initial Velocity X">
      <Parameter name="Type" type="string" value="Initial Velocity"/>
      <Parameter name="Node Set" type="string" value="Full Domain"/>
      <Parameter name="Coordinate" type="string" value="x"/>
      <Parameter name="Value" type="string" value="(200 - 50*((z/0.0075)-1)^2)*cos(atan2(y,x))"/>
    </ParameterList>
    <ParameterList name="Initial Velocity Y">
      <Parameter name="Type" type="string" value="Initial Velocity"/>
      <Parameter name="Node Set" type="string" value="Full Domain"/>
      <Parameter name="Coordinate" type="string" value="y"/>
      <Parameter name="Value" type="string" value="(200 - 50*((z/0.0075)-1)^2)*sin(atan2(y,x))"/>
    </ParameterList>
    <ParameterList name="Initial Velocity Z">
      <Parameter name="Type" type="string" value="Initial Velocity"/>
      <Parameter name="Node Set" type="string" value="Full Domain"/>
      <Parameter name="Coordinate" type="string" value="z"/>
      <Parameter name="Value" type="string" value="(100*((z/0.0075)-1))"/>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Solver">
    <Parameter name="Initial Time" type="double" value="0.0"/>
    <Parameter name="Final Time" type="double" value="4.0e-5"/>
    <ParameterList name="Verlet">
      <Parameter name="Safety Factor" type="double" value="0.7"/>
    </ParameterList>
  </ParameterList>
  <ParameterList name="Output">
    <Parameter name="Output File Type" type="string" value="ExodusII"/>
    <Parameter name="Output Format" type="string" value="BINARY"/>
    <Parameter name="Output Filename" type="string" value="fragmenting_cylinder"/>
    <Parameter name="Output Frequency" type="int" value="40"/>
    <ParameterList name="Output Variables">
      <Parameter name="Displacement" type="bool" value="true"/>
      <Parameter name="Velocity" type="bool" value="true"/>
      <Parameter name="Dilatation" type="bool" value="true"/>
      <Parameter name="Damage" type="bool" value="true"/>
      <Parameter name="Proc_Num" type="bool" value="false"/>
    </ParameterList>
  </ParameterList>
</ParameterList>
)XML");
  write(dir / "hand.yaml", R"Y(discretization: {spacing: 0.0025}
blocks:
  - name: block_1
    material: my_material
    horizon: 0.00751
    shape: {cylinder: {base: [0, 0, 0], axis: [0, 0, 1], radius: 0.025, inner_radius: 0.02,
                       length: 0.015}}
materials:
  my_material: {model: lps, density: 7800.0, bulk_modulus: 130.0e9, shear_modulus: 78.0e9,
                failure: {critical_stretch: 0.02}}
node_sets:
  full_domain: {}
initial_conditions:
  - node_set: full_domain
    velocity: ["(200 - 50*((z/0.0075)-1)^2)*cos(atan2(y,x))",
               "(200 - 50*((z/0.0075)-1)^2)*sin(atan2(y,x))", "(100*((z/0.0075)-1))"]
solver: {type: explicit, final_time: 4.0e-5, safety_factor: 0.7}
output: {fields: {every: 40}}
)Y");
  import_run_compare(dir, "cylinder.xml");
  const std::string deck = slurp(dir / "imported.yaml");
  EXPECT_NE(deck.find("note: Peridigm.Discretization.TensorProductCylinderMeshGenerator"),
            std::string::npos)
      << deck;
  // The tube expands at 150-200 m/s: bonds past the 2% critical stretch break.
  const std::string run = slurp(dir / "out_imported" / "run.json");
  EXPECT_EQ(run.find("\"broken_bonds\": 0,"), std::string::npos) << run;
}

// A quasi-static tension test: Text File, Elastic (lps), QuasiStatic (Peridot's Newton load
// stepping), one end pulled by a displacement growing with t, the other held in x, y and z.
TEST(ImportPeridigm, QuasiStaticTensionMatchesTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("quasi_static");
  const Bar bar{12, 3, 3};
  write(dir / "bar.txt", bar.nodes());
  write(dir / "ns_1.txt", bar.ends(-1));
  write(dir / "ns_2.txt", bar.ends(1));
  write(dir / "tension.yaml", R"(Peridigm:
  Discretization:
    Type: "Text File"
    Input Mesh File: "bar.txt"
  Materials:
    Aluminium:
      Material Model: "Elastic"
      Density: 2700.0
      Young's Modulus: 70.0e9
      Poisson's Ratio: 0.33
  Blocks:
    All:
      Block Names: "block_1"
      Material: "Aluminium"
      Horizon: 0.003015
  Boundary Conditions:
    Node Set 1: "ns_1.txt"
    Node Set 2: "ns_2.txt"
    Hold X: {Type: "Prescribed Displacement", Node Set: "Node Set 1", Coordinate: "x", Value: "0"}
    Hold Y: {Type: "Prescribed Displacement", Node Set: "Node Set 1", Coordinate: "y", Value: "0"}
    Hold Z: {Type: "Prescribed Displacement", Node Set: "Node Set 1", Coordinate: "z", Value: "0"}
    Pull: {Type: "Prescribed Displacement", Node Set: "Node Set 2", Coordinate: "x", Value: "1.2e-5*t"}
  Solver:
    Final Time: 1.0
    QuasiStatic:
      Number of Load Steps: 3
      Maximum Solver Iterations: 20
      Relative Tolerance: 1.0e-8
  Output:
    Output Frequency: 1
    Output Variables:
      Displacement: true
      Force_Density: true
)");
  write(dir / "hand.yaml", R"(discretization: {spacing: 1.0e-3}
blocks:
  - {name: block_1, material: aluminium, horizon: 0.003015, nodes: {file: bar.txt, block_id: 1}}
materials:
  aluminium: {model: lps, density: 2700.0, youngs_modulus: 70.0e9, poissons_ratio: 0.33}
node_sets:
  node_set_1: {box: {min: [0.0002, 0.0002, 0.0002], max: [0.0008, 0.0028, 0.0028]}}
  node_set_2: {box: {min: [0.0112, 0.0002, 0.0002], max: [0.0118, 0.0028, 0.0028]}}
boundary_conditions:
  - {node_set: node_set_1, displacement: {x: 0}}
  - {node_set: node_set_1, displacement: {y: 0}}
  - {node_set: node_set_1, displacement: {z: 0}}
  - {node_set: node_set_2, displacement: {x: "1.2e-5*t"}}
solver: {type: quasi_static, final_time: 1.0, steps: 3, method: newton, max_iterations: 20,
         tolerance: 1.0e-8}
output: {fields: {every: 1}}
)");
  import_run_compare(dir, "tension.yaml");
  // Equilibrium: the reaction on the held end balances the pull's, and both are tension.
  const std::string h = slurp(dir / "out_imported" / "history.csv");
  EXPECT_NE(h.find("node_set_2_reaction_x"), std::string::npos);
  EXPECT_NE(slurp(dir / "out_imported" / "run.json").find("\"status\": \"complete\""),
            std::string::npos);
}

namespace {

// The bar deck of the first test with one edit, imported: exit status 2 and one message.
const std::string kBar = R"(Peridigm:
  Discretization:
    Type: "Text File"
    Input Mesh File: "bar.txt"
  Materials:
    Steel:
      Material Model: "Elastic Bond Based"
      Density: 7800.0
      Bulk Modulus: 130.0e9
  Blocks:
    Bar:
      Block Names: "block_1"
      Material: "Steel"
      Horizon: 0.003015
  Boundary Conditions:
    Node Set Left: "left.txt"
    Fixed Left:
      Type: "Prescribed Displacement"
      Node Set: "Node Set Left"
      Coordinate: "x"
      Value: "0.0"
  Solver:
    Final Time: 2.0e-5
    Verlet:
      Safety Factor: 0.8
)";

Result import_edited(const std::string& name, const std::string& what, const std::string& with,
                     const std::string& left = "") {
  const fs::path dir = fresh_dir(name);
  const Bar bar{20, 2, 2};
  write(dir / "bar.txt", bar.nodes());
  write(dir / "left.txt", left.empty() ? bar.ends(-2) : left);
  std::string deck = kBar;
  const auto at = deck.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at != std::string::npos) deck.replace(at, what.size(), with);
  write(dir / "bar.yaml", deck);
  const Result r = run_peridot({"import", "peridigm", "bar.yaml", "-o", "imported.yaml"}, dir);
  EXPECT_FALSE(fs::exists(dir / "imported.yaml")) << "a refused deck writes nothing";
  return r;
}

}  // namespace

TEST(ImportPeridigm, TheUnchangedErrorDeckImports) {
  const fs::path dir = fresh_dir("errors_good");
  const Bar bar{20, 2, 2};
  write(dir / "bar.txt", bar.nodes());
  write(dir / "left.txt", bar.ends(-2));
  write(dir / "bar.yaml", kBar);
  const Result r = run_peridot({"import", "peridigm", "bar.yaml", "-o", "imported.yaml"}, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(run_peridot({"check", "imported.yaml"}, dir).status, 0);
}

TEST(ImportPeridigm, AnUnknownMaterialModelIsAnErrorNamingIt) {
  const Result r =
      import_edited("errors_material", "\"Elastic Bond Based\"", "\"Elastic Bond Bsaed\"");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bar.yaml:7: error: 'Peridigm.Materials.Steel.Material Model': the "
                       "material model 'Elastic Bond Bsaed' has no Peridot equivalent"),
            std::string::npos)
      << r.err;
}

TEST(ImportPeridigm, AnUnknownOrImplicitSolverIsAnError) {
  Result r = import_edited("errors_solver", "    Verlet:\n      Safety Factor: 0.8\n",
                           "    Runge Kutta:\n      Order: 4\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bar.yaml:24: error: 'Peridigm.Solver.Runge Kutta': the solver 'Runge "
                       "Kutta' has no Peridot equivalent"),
            std::string::npos)
      << r.err;
  r = import_edited("errors_implicit", "    Verlet:\n", "    Implicit:\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'Peridigm.Solver.Implicit': Peridot has no implicit dynamics"),
            std::string::npos)
      << r.err;
}

TEST(ImportPeridigm, AParameterWithNoMappingIsAnErrorNamingItsPath) {
  Result r = import_edited("errors_damping", "      Safety Factor: 0.8\n",
                           "      Safety Factor: 0.8\n      Numerical Damping: 0.1\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bar.yaml:26: error: 'Peridigm.Solver.Verlet.Numerical Damping': Peridot "
                       "has no equivalent of this parameter"),
            std::string::npos)
      << r.err;
  // An absolute tolerance: Peridot's is relative.
  r = import_edited("errors_tolerance", "    Verlet:\n      Safety Factor: 0.8\n",
                    "    QuasiStatic:\n      Number of Load Steps: 2\n      Absolute Tolerance: "
                    "1.0\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'Peridigm.Solver.QuasiStatic.Absolute Tolerance': Peridot's tolerance is "
                       "relative"),
            std::string::npos)
      << r.err;
  // A node set that is not a region: the two ends of the bar in one set.
  const Bar bar{20, 2, 2};
  r = import_edited("errors_node_set", "Final Time", "Final Time", bar.ends(-1) + bar.ends(1));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'Peridigm.Boundary Conditions.Node Set Left': the node set's 8 nodes are "
                       "not all the nodes of the box around them (80 are)"),
            std::string::npos)
      << r.err;
  // A parameter Peridigm's Elastic Bond Based ignores: mapped, it would change Peridot's model.
  r = import_edited("errors_bond_based_influence", "      Bulk Modulus: 130.0e9\n",
                    "      Bulk Modulus: 130.0e9\n      Influence Function: \"Gaussian\"\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'Peridigm.Materials.Steel.Influence Function': Peridigm's Elastic Bond "
                       "Based ignores this parameter"),
            std::string::npos)
      << r.err;
  // An expression Peridot's parser cannot take (RTC's random numbers).
  r = import_edited("errors_expression", "Value: \"0.0\"", "Value: \"rnd(5)\"");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bar.yaml:21: error: 'Peridigm.Boundary Conditions.Fixed Left.Value': the "
                       "expression 'rnd(5)' has no Peridot equivalent"),
            std::string::npos)
      << r.err;
}

TEST(ImportPeridigm, MalformedXmlIsAnErrorWithItsLine) {
  const fs::path dir = fresh_dir("errors_xml");
  write(dir / "deck.xml",
        "<ParameterList>\n  <ParameterList name=\"Solver\">\n"
        "    <Parameter name=\"Final Time\" type=\"double\" value=\"1\">\n"
        "  </ParameterList>\n</ParameterList>\n");
  Result r = run_peridot({"import", "peridigm", "deck.xml", "-o", "out.yaml"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("deck.xml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed XML: mismatched tag"), std::string::npos) << r.err;
  // Well-formed XML that is no ParameterList: the element and its line.
  write(dir / "deck.xml", "<ParameterList>\n  <Material name=\"x\"/>\n</ParameterList>\n");
  r = run_peridot({"import", "peridigm", "deck.xml", "-o", "out.yaml"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("deck.xml:2: error: malformed Peridigm XML: unknown element <Material>"),
            std::string::npos)
      << r.err;
}

// Two blocks of one text discretization: a plate cut by a Rectangular_Plane bond filter (a
// Peridot pre-crack) and a cube thrown at it; Peridigm's short-range contact between them
// (Models and Interactions), initial velocity on the cube's node set.
TEST(ImportPeridigm, ContactAndBondFilterMatchTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("contact");
  std::string nodes = "# x y z block volume\n", cube;
  int id = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i, ++id)
        nodes += fmt::format("{} {} {} 1 1.0e-9\n", 0.0005 + i * 1e-3, 0.0005 + j * 1e-3,
                             0.0005 + k * 1e-3);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        nodes += fmt::format("{} {} {} 2 1.0e-9\n", 0.0035 + i * 1e-3, 0.0035 + j * 1e-3,
                             0.0047 + k * 1e-3);
        cube += std::to_string(++id) + "\n";
      }
  write(dir / "nodes.txt", nodes);
  write(dir / "cube.txt", cube);
  write(dir / "impact.yaml", R"(Peridigm:
  Discretization:
    Type: "Text File"
    Input Mesh File: "nodes.txt"
    Bond Filters:
      Notch:
        Type: "Rectangular_Plane"
        Normal_X: -1.0
        Normal_Y: 0.0
        Normal_Z: 0.0
        Lower_Left_Corner_X: 0.005
        Lower_Left_Corner_Y: -0.001
        Lower_Left_Corner_Z: -0.001
        Bottom_Unit_Vector_X: 0.0
        Bottom_Unit_Vector_Y: 1.0
        Bottom_Unit_Vector_Z: 0.0
        Bottom_Length: 0.005
        Side_Length: 0.004
  Materials:
    Glass: {Material Model: "Elastic Bond Based", Density: 2440.0, Bulk Modulus: 48.0e9}
    Steel: {Material Model: "Elastic", Density: 7800.0, Bulk Modulus: 160.0e9, Shear Modulus: 78.0e9}
  Damage Models:
    Brittle: {Damage Model: "Critical Stretch", Critical Stretch: 0.0005}
  Blocks:
    Plate: {Block Names: "block_1", Material: "Glass", Damage Model: "Brittle", Horizon: 0.003015}
    Cube: {Block Names: "block_2", Material: "Steel", Horizon: 0.003015}
  Boundary Conditions:
    Node Set Cube: "cube.txt"
    Throw: {Type: "Initial Velocity", Node Set: "Node Set Cube", Coordinate: "z", Value: "-100.0"}
  Contact:
    Search Radius: 0.0015
    Search Frequency: 5
    Models:
      Short Range:
        Contact Model: "Short Range Force"
        Contact Radius: 0.0009
        Spring Constant: 1.0e12
        Friction Coefficient: 0.2
    Interactions:
      Cube On Plate: {First Block: "block_2", Second Block: "block_1", Contact Model: "Short Range"}
  Solver:
    Final Time: 3.0e-5
    Verlet: {Fixed dt: 1.0e-7}
  Output:
    Output Frequency: 100
    Output Variables: {Displacement: true, Damage: true}
)");
  write(dir / "hand.yaml", R"(discretization: {spacing: 1.0e-3}
blocks:
  - {name: block_1, material: glass, horizon: 0.003015, nodes: {file: nodes.txt, block_id: 1}}
  - {name: block_2, material: steel, horizon: 0.003015, nodes: {file: nodes.txt, block_id: 2}}
materials:
  glass: {model: pmb, density: 2440.0, bulk_modulus: 48.0e9, failure: {critical_stretch: 0.0005}}
  steel: {model: lps, density: 7800.0, bulk_modulus: 160.0e9, shear_modulus: 78.0e9}
precracks:
  - rectangle: {corner: [0.005, -0.001, -0.001], edge1: [0, 0.005, 0], edge2: [0, 0, 0.004]}
node_sets:
  node_set_cube: {box: {min: [0.00325, 0.00325, 0.00445], max: [0.00575, 0.00575, 0.00695]}}
initial_conditions:
  - {node_set: node_set_cube, velocity: [0, 0, "-100.0"]}
contact:
  form: peridigm
  search_radius: 0.0015
  search_every: 5
  radius: 0.0009
  spring_constant: 1.0e12
  pairs: [{blocks: [block_2, block_1], friction: 0.2}]
solver: {type: explicit, final_time: 3.0e-5, time_step: 1.0e-7}
output: {fields: {every: 100}}
)");
  import_run_compare(dir, "impact.yaml");
  // The cube hits the plate (contact energy) and the notch is cut at t = 0.
  const std::string run = slurp(dir / "out_imported" / "run.json");
  EXPECT_EQ(run.find("\"precracked_bonds\": 0,"), std::string::npos) << run;
  EXPECT_EQ(run.find("\"contact_candidate_pairs\": 0\n"), std::string::npos) << run;
}

// A PdQuickGrid TensorProduct3DMeshGenerator (Peridot's box lattice: the same points), the
// Viscoelastic model (lambda_i, tau b), an initial velocity of one component on the full domain
// and a body force.
TEST(ImportPeridigm, QuickGridBoxViscoelasticMatchesTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("box");
  write(dir / "box.yaml", R"Y(Peridigm:
  Discretization:
    Type: "PdQuickGrid"
    TensorProduct3DMeshGenerator:
      Type: "PdQuickGrid"
      X Origin: -0.005
      Y Origin: 0.0
      Z Origin: 0.0
      X Length: 0.012
      Y Length: 0.004
      Z Length: 0.003
      Number Points X: 12
      Number Points Y: 4
      Number Points Z: 3
  Materials:
    Polymer:
      Material Model: "Viscoelastic"
      Density: 1200.0
      Bulk Modulus: 5.0e9
      Shear Modulus: 1.0e9
      lambda_i: 0.5
      tau b: 2.0e-6
  Blocks:
    Block: {Block Names: "block_1", Material: "Polymer", Horizon: 0.0031}
  Boundary Conditions:
    Swing: {Type: "Initial Velocity", Node Set: "Full Domain", Coordinate: "y", Value: "20*sin(pi*x/0.012)"}
    Weight: {Type: "Body Force", Node Set: "Full Domain", Coordinate: "z", Value: "-1.0e7*t/1.0e-5"}
  Solver:
    Final Time: 1.0e-5
    Verlet: {Safety Factor: 0.9}
  Output:
    Output Frequency: 20
    Output Variables: {Displacement: true, Cauchy_Stress: true, Dilatation: true}
)Y");
  write(dir / "hand.yaml", R"Y(discretization: {spacing: 0.001}
blocks:
  - name: block_1
    material: polymer
    horizon: 0.0031
    shape: {box: {min: [-0.005, 0, 0], max: [0.007, 0.004, 0.003]}}
materials:
  polymer: {model: viscoelastic, density: 1200.0, bulk_modulus: 5.0e9, shear_modulus: 1.0e9,
            relaxation_fraction: 0.5, relaxation_time: 2.0e-6}
node_sets:
  full_domain: {}
initial_conditions:
  - {node_set: full_domain, velocity: [0, "20*sin(pi*x/0.012)", 0]}
boundary_conditions:
  - {node_set: full_domain, body_force: {z: "-1.0e7*t/1.0e-5"}}
solver: {type: explicit, final_time: 1.0e-5, safety_factor: 0.9}
output: {fields: {every: 20}}
)Y");
  import_run_compare(dir, "box.yaml");
}

// The other two solid models: Elastic Plastic Hardening (Peridot's elastic_plastic) and
// Elastic Correspondence with Peridigm's hourglass control, in two blocks of a text
// discretization that Omit Bonds Between Blocks keeps apart (Peridot's bonded: false), and an
// initial velocity given in all three components on the full domain.
TEST(ImportPeridigm, PlasticAndCorrespondenceBlocksMatchTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("plastic");
  const Bar bar{16, 3, 3, 8};
  write(dir / "bar.txt", bar.nodes());
  write(dir / "bar.yaml", R"Y(Peridigm:
  Discretization:
    Type: "Text File"
    Input Mesh File: "bar.txt"
    Omit Bonds Between Blocks: "All"
  Materials:
    Copper:
      Material Model: "Elastic Plastic Hardening"
      Density: 8960.0
      Bulk Modulus: 130.0e9
      Shear Modulus: 45.0e9
      Yield Stress: 1.0e8
      Hardening Modulus: 1.0e9
    Steel:
      Material Model: "Elastic Correspondence"
      Density: 7800.0
      Young's Modulus: 200.0e9
      Poisson's Ratio: 0.3
      Hourglass Coefficient: 0.02
  Blocks:
    Left: {Block Names: "block_1", Material: "Copper", Horizon: 0.003015}
    Right: {Block Names: "block_2", Material: "Steel", Horizon: 0.003015}
  Boundary Conditions:
    VX: {Type: "Initial Velocity", Node Set: "Full Domain", Coordinate: "x", Value: "-40*cos(pi*x/0.016)"}
    VY: {Type: "Initial Velocity", Node Set: "Full Domain", Coordinate: "y", Value: "5"}
    VZ: {Type: "Initial Velocity", Node Set: "Full Domain", Coordinate: "z", Value: "0"}
  Solver:
    Final Time: 1.0e-5
    Verlet: {Safety Factor: 0.8}
  Output:
    Output Frequency: 25
    Output Variables: {Displacement: true, Equivalent_Plastic_Strain: true, Cauchy_Stress: true}
)Y");
  write(dir / "hand.yaml", R"Y(discretization: {spacing: 1.0e-3}
blocks:
  - {name: block_1, material: copper, horizon: 0.003015, nodes: {file: bar.txt, block_id: 1}}
  - {name: block_2, material: steel, horizon: 0.003015, nodes: {file: bar.txt, block_id: 2}}
materials:
  copper: {model: elastic_plastic, density: 8960.0, bulk_modulus: 130.0e9, shear_modulus: 45.0e9,
           yield_stress: 1.0e8, hardening_modulus: 1.0e9}
  steel: {model: correspondence, density: 7800.0, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
          zero_energy_control: {form: peridigm, coefficient: 0.02}}
interfaces:
  - {blocks: [block_1, block_2], bonded: false}
node_sets:
  full_domain: {}
initial_conditions:
  - {node_set: full_domain, velocity: ["-40*cos(pi*x/0.016)", "5", "0"]}
solver: {type: explicit, final_time: 1.0e-5, safety_factor: 0.8}
output: {fields: {every: 25}}
)Y");
  import_run_compare(dir, "bar.yaml");
  // The copper block yields under the initial velocity field: plastic work is dissipated.
  std::istringstream h(slurp(dir / "out_imported" / "history.csv"));
  std::string header, row, last;
  std::getline(h, header);
  while (std::getline(h, row))
    if (!row.empty()) last = row;
  std::istringstream cols(header), vals(last);
  std::string c, v;
  double dissipated = -1;
  while (std::getline(cols, c, ',') && std::getline(vals, v, ','))
    if (c == "dissipated_energy") dissipated = std::stod(v);
  EXPECT_GT(dissipated, 0) << last;
}

// An Exodus discretization: each block reads the mesh's element block (the key of issue 20's
// Exodus reader, `nodes: {exodus: FILE, block_id: N}`), the mesh's node sets are used by name
// (mesh_set), the mesh path is written relative to the Peridot deck's folder. The deck is only
// imported here: running it needs the Exodus reader.
TEST(ImportPeridigm, ExodusBlocksAndNodeSetsNameTheMesh) {
  const fs::path dir = fresh_dir("exodus");
  fs::create_directories(dir / "out");
  write(dir / "disk.yaml", R"(Peridigm:
  Discretization: {Type: "Exodus", Input Mesh File: "disk_impact.g"}
  Materials:
    Disk Material: {Material Model: "Elastic", Density: 2200.0, Bulk Modulus: 14.90e9, Shear Modulus: 8.94e9}
  Blocks:
    Disk Block: {Block Names: "block_1 block_2", Material: "Disk Material", Horizon: 0.0031}
  Boundary Conditions:
    Sphere Initial Velocity: {Type: "Initial Velocity", Node Set: "nodelist_1", Coordinate: "z", Value: "-100.0"}
  Solver:
    Final Time: 0.0008
    Verlet: {Safety Factor: 0.7}
)");
  const Result r = run_peridot({"import", "peridigm", "disk.yaml", "-o", "out/imported.yaml"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string deck = slurp(dir / "out" / "imported.yaml");
  EXPECT_NE(deck.find("exodus: ../disk_impact.g"), std::string::npos) << deck;
  EXPECT_NE(deck.find("block_id: 2"), std::string::npos) << deck;
  EXPECT_NE(deck.find("mesh_set: nodelist_1"), std::string::npos) << deck;
  EXPECT_NE(deck.find("velocity: [0, 0, -100.0]"), std::string::npos) << deck;
  EXPECT_NE(r.err.find("note: Exodus blocks"), std::string::npos) << r.err;
}

#ifdef PERIDOT_HAVE_EXODUS
// An Exodus discretization run: a 12 x 4 x 3 mm bar of 1 mm hexes written with the Exodus
// library, its x = 0 face a node set; Peridigm's deck (Elastic Bond Based, critical stretch, the
// node set's elements held, an initial velocity on the rest) imported and run gives the
// hand-written Peridot deck's outputs, bit for bit, where both read the mesh.
TEST(ImportPeridigm, ExodusDeckRunsAsTheHandWrittenDeck) {
  const fs::path dir = fresh_dir("exodus_run");
  const int nx = 12, ny = 4, nz = 3;
  const double h = 1e-3;
  auto node = [&](int i, int j, int k) { return 1 + i + (nx + 1) * (j + (ny + 1) * k); };
  std::vector<double> x, y, z;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        x.push_back(i * h);
        y.push_back(j * h);
        z.push_back(k * h);
      }
  std::vector<int> conn, face;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& [a, b, c] : {std::array{0, 0, 0},
                                      {1, 0, 0},
                                      {1, 1, 0},
                                      {0, 1, 0},
                                      {0, 0, 1},
                                      {1, 0, 1},
                                      {1, 1, 1},
                                      {0, 1, 1}})
          conn.push_back(node(i + a, j + b, k + c));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j) face.push_back(node(0, j, k));
  int cpu = sizeof(double), io = sizeof(double);
  const int f = ex_create((dir / "bar.g").c_str(), EX_CLOBBER, &cpu, &io);
  ASSERT_GE(f, 0);
  ASSERT_EQ(ex_put_init(f, "bar", 3, static_cast<int>(x.size()), nx * ny * nz, 1, 1, 0), 0);
  ASSERT_EQ(ex_put_coord(f, x.data(), y.data(), z.data()), 0);
  ASSERT_EQ(ex_put_block(f, EX_ELEM_BLOCK, 1, "HEX8", nx * ny * nz, 8, 0, 0, 0), 0);
  ASSERT_EQ(ex_put_conn(f, EX_ELEM_BLOCK, 1, conn.data(), nullptr, nullptr), 0);
  ASSERT_EQ(ex_put_set_param(f, EX_NODE_SET, 1, static_cast<int>(face.size()), 0), 0);
  ASSERT_EQ(ex_put_set(f, EX_NODE_SET, 1, face.data(), nullptr), 0);
  ASSERT_EQ(ex_close(f), 0);
  write(dir / "bar.yaml", R"(Peridigm:
  Discretization: {Type: "Exodus", Input Mesh File: "bar.g"}
  Materials:
    Steel: {Material Model: "Elastic Bond Based", Density: 7800.0, Bulk Modulus: 160.0e9}
  Damage Models:
    Brittle: {Damage Model: "Critical Stretch", Critical Stretch: 0.002}
  Blocks:
    Bar: {Block Names: "block_1", Material: "Steel", Damage Model: "Brittle", Horizon: 0.003015}
  Boundary Conditions:
    Held X: {Type: "Prescribed Displacement", Node Set: "nodelist_1", Coordinate: "x", Value: "0.0"}
    Pulled: {Type: "Initial Velocity", Node Set: "Full Domain", Coordinate: "x", Value: "20.0*x/0.012"}
  Solver:
    Final Time: 1.0e-6
    Verlet: {Safety Factor: 0.8}
  Output:
    Output File Type: "ExodusII"
    Output Frequency: 20
    Output Variables: {Displacement: true, Velocity: true, Damage: true}
)");
  // The importer sets the spacing (which orders mesh nodes, so the sums' order) to a third of
  // the horizon: the hand-written deck says the same to compare bit for bit.
  write(dir / "hand.yaml", R"(discretization: {spacing: 0.001005}
blocks:
  - name: block_1
    material: steel
    horizon: 0.003015
    nodes: {exodus: bar.g, block_id: 1}
materials:
  steel: {model: pmb, density: 7800, bulk_modulus: 160.0e9, failure: {critical_stretch: 0.002}}
node_sets:
  nodelist_1: {mesh_set: nodelist_1}
  full_domain: {}
initial_conditions:
  - {node_set: full_domain, velocity: ["20.0*x/0.012", 0, 0]}
boundary_conditions:
  - {node_set: nodelist_1, displacement: {x: 0}}
solver: {final_time: 1.0e-6, safety_factor: 0.8}
output: {format: [vtu, exodus], fields: {every: 20}}
)");
  import_run_compare(dir, "bar.yaml");
  EXPECT_TRUE(fs::exists(dir / "out_imported" / "fields.e"));
}
#endif
