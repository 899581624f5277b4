#pragma once
// Impact measurements (`peridot post impact`): a projectile's exit velocity, and on the front
// and back faces of the target the number of radial cracks and the equivalent radius of the
// damaged hole, as the ceramic-tile study reports them.
//
// - Exit velocity: the projectile block's centre-of-mass velocity along the impact axis in the
//   last row of history.csv (columns <block>_com_velocity_*).
// - Faces: the target's nodes within 0.6 spacings of its extreme reference positions along the
//   axis; the front face is the one nearer the projectile.
// - Hole: the face is cut into angular sectors about the axis; in each sector, rings of one
//   spacing are walked outward from the axis while at least half of a ring's nodes have damage
//   >= threshold. The hole's area is sum r_k^2 dphi / 2 over sectors, and its equivalent
//   radius sqrt(area / pi). Thin radial cracks do not extend it: they fill a small part of a
//   ring.
// - Radial cracks: the nodes in an annulus one spacing wide at the circle radius are binned by
//   angle (bins one spacing long); a bin is damaged when its most damaged node reaches the
//   threshold; runs of damaged bins (gaps of one bin are bridged) are the cracks.
#include <filesystem>
#include <string>

#include "peridot/core/vec3.hpp"

namespace peridot::post {

struct ImpactOptions {
  std::string projectile = "rod", target = "tile";  // block names
  Vec3 axis{0, 0, 1};
  double threshold = 0.4;    // damage that marks cracks and the hole
  double circle = 0;         // circle radius for the crack count; 0: 1.5 x hole + 4 spacings
  int sectors = 72;          // for the hole
  int frame = -1;            // frame index; -1: the last
  bool write_faces = false;  // write OUT_DIR/impact_front.csv, impact_back.csv (x, y, damage)
};

struct FaceMeasure {
  double level = 0;        // axial reference coordinate of the face
  std::size_t nodes = 0;   // nodes in the face layer
  double hole_radius = 0;  // equivalent radius (m)
  double circle = 0;       // radius of the crack-count circle (m)
  int radial_cracks = 0;
};

struct ImpactMeasure {
  double time = 0;                                 // of the frame
  double initial_velocity = 0, exit_velocity = 0;  // along -axis... signed speed along the axis
  double spacing = 0;                              // target's, from its node volumes
  Vec3 center;                                     // impact axis point (projectile's start)
  FaceMeasure front, back;
};

ImpactMeasure measure_impact(const std::filesystem::path& out_dir, const ImpactOptions& opt);

}  // namespace peridot::post
