#pragma once
// Crack measurement from the damage field (`peridot post cracks`).
//
// Each frame's damage is binned onto a square grid of the lattice spacing in the analysis plane
// (a 2D model's plane; for a 3D plate the plane normal to its thinnest extent, the damage
// averaged through the thickness). Cells whose mean damage reaches the threshold form the
// damaged band; damage already present in the first frame (the pre-cracks' own) is left out.
// Small holes in the band are filled, the band is thinned to a one-cell skeleton (Zhang-Suen),
// and the skeleton is grown from each seed (pre-crack tip or nucleation site) as a
// shortest-path tree. Side branches shorter than the prune length are thinning spurs and are
// removed; what remains is a tree of branches (polylines), whose leaves are the crack tips and
// whose forks are branching events. Tips are followed from frame to frame; their speed is the
// slope of a least-squares line through the crack length (along the path, from the seed) over
// a few frames.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot::post {

struct CrackOptions {
  double threshold = 0.35;      // a cell is damaged when its mean damage >= threshold
  Vec3 direction{1, 0, 0};      // angles are measured to this direction (in the plane)
  std::vector<Vec3> seeds;      // pre-crack tips / nucleation sites; none: from the deck
  int plane_normal = -1;        // axis normal to the analysis plane: 0, 1, 2; -1: automatic
  double spacing = 0;           // grid cell; 0: from the deck, else the nodes' spacing
  double horizon = 0;           // 0: from the deck, else 3 spacings
  double prune = 0;             // side branches shorter than this are removed; 0: automatic
  double attach = 0;            // a seed takes the skeleton within this distance; 0: 2δ + 2Δx
  double simplify = 0;          // polyline simplification tolerance; 0: 2Δx
  double zone = 0;              // parts of the band holding a disc of this radius are damage
                                // zones, not cracks; 0: 2δ; negative: keep them
  double initial_length = 0;    // a branch's initial angle is fitted over this; 0: 5δ
  int fit_frames = 5;           // frames in the tip-speed fit
  bool exclude_initial = true;  // leave out the damage of the first frame
  bool nucleation = true;       // skeleton parts that no seed reaches become new seeds
};

struct Segment {
  Vec3 a, b;  // ends (vertices of the simplified polyline)
  double length = 0;
  double angle_deg = 0;         // of the least-squares line through its points, 0..180
  double signed_angle_deg = 0;  // the same, counter-clockwise about the plane normal
};

struct Branch {
  int seed = 0;
  int id = 0;                     // index in FrameCracks::branches
  int parent = -1;                // branch this one leaves from; -1: starts at the seed
  std::vector<Vec3> points;       // from its start (seed or fork) to its end, one per cell
  std::vector<Segment> segments;  // the simplified polyline
  double length = 0;              // of the simplified polyline
  double angle_deg = 0;           // least-squares line through all its points
  double signed_angle_deg = 0;
  double chord_angle_deg = 0;    // start -> end
  double initial_angle_deg = 0;  // least-squares line through its first initial_length
  double initial_signed_angle_deg = 0;
  bool tip = false;  // ends at a crack tip (no branch leaves its end)
};

struct Tip {
  int seed = 0;
  int track = -1;  // the same tip across frames (CrackHistory::tracks)
  Vec3 position;
  double length = 0;  // crack length from the seed to this tip along the path
  double speed = 0;   // d length / dt, fitted over fit_frames frames
};

struct Fork {
  int seed = 0;
  Vec3 position;
  int branches = 0;  // branches that leave it
};

struct FrameCracks {
  int frame = 0;  // index in the frame list
  double time = 0;
  std::vector<Branch> branches;
  std::vector<Tip> tips;
  std::vector<Fork> forks;
};

struct BranchingEvent {
  int seed = 0;
  int frame = 0;
  double time = 0;
  Vec3 position;
};

struct CrackHistory {
  std::vector<Vec3> seeds;               // all seeds (given, from the deck, nucleated), in order
  std::vector<std::string> seed_origin;  // "option", "deck", "nucleation"
  double spacing = 0, horizon = 0, prune = 0, attach = 0, simplify = 0, zone = 0;
  int plane_normal = 2;
  std::vector<FrameCracks> frames;
  std::vector<BranchingEvent> events;
};

// The analysis of a set of frames of one model (the same nodes in every frame).
// positions: 3 n reference positions; damage[k]: n values of frame k. initial: the damage left
// out as the pre-cracks' own (exclude_initial); null: damage[0].
CrackHistory analyze_cracks(const std::vector<double>& positions,
                            const std::vector<std::vector<double>>& damage,
                            const std::vector<double>& times, const CrackOptions& options,
                            const std::vector<double>* initial = nullptr);

// Seeds from pre-crack parallelograms: the ends of their traces in the analysis plane that lie
// inside the body with material beyond them.
std::vector<Vec3> precrack_tips(const std::vector<double>& positions,
                                const std::vector<std::array<Vec3, 3>>& precracks, int plane_normal,
                                double spacing);

// Selects frames: "all", "last", or a comma list of indices and ranges a-b (negative counts
// from the end). Errors name the option.
std::vector<int> select_frames(const std::string& spec, int count);

// Reads OUT_DIR (fields.pvd, the frames, and run.json: the blocks' smallest spacing and largest
// horizon where options give none, the pre-cracks' tips as seeds where options give no seed;
// an InputError names a key an older run.json lacks), analyses the frames selected.
CrackHistory analyze_output(const std::filesystem::path& out_dir, CrackOptions options,
                            const std::string& frames = "all");

// Writes paths.csv, branches.csv, segments.csv, tips.csv, branching.csv and seeds.csv into dir.
void write_crack_csv(const CrackHistory& h, const std::filesystem::path& dir);

}  // namespace peridot::post
