#pragma once
// Periodic cells: the model's box repeats along its periodic axes, and families wrap across
// the box's faces.
//
// Peridot wraps them with images: copies of the nodes that lie within reach of a face, shifted
// by one box length across it, which stand beside the box as ghost nodes. A bond that crosses a
// face joins a node to the image of its partner. The kernels therefore see ordinary neighbours
// (they take xi = X_j - X_i from the positions), and the halo exchange fills an image's
// displacement, velocity and material state from its source node exactly as it fills a
// distributed run's ghosts. Images are numbered after the model's nodes, in a fixed order, so
// that every node sums its bonds in the same order on any number of ranks and threads.
//
// A cell may deform: with a strain rate edot its length along each periodic axis grows as
// L (1 + edot t), and an image whose offset from its source is S moves with
// u_image = u_source + edot t S and v_image = v_source + edot S. A body given the velocity
// edot (x - c) then expands uniformly with no free surface anywhere: Grady's fragmentation
// experiment.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace peridot::neighbor {

struct PeriodicBox {
  std::array<bool, 3> axis{};  // periodic along x, y, z
  std::array<double, 3> lo{}, length{};
  bool any() const { return axis[0] || axis[1] || axis[2]; }
};

struct Images {
  std::vector<std::uint32_t> source;  // the node each image copies
  std::vector<double> shift;          // 3 per image: its offset S from its source
  std::size_t size() const { return source.size(); }
};

// The images of the nodes x (3 n, interleaved) that lie within `reach` of the box along every
// periodic axis (all an owned node's family can reach, for reach at least the largest search
// radius). Ordered by shift (each periodic axis over -1, 0, +1 lengths, x slowest), then by
// source. The box must be longer than 2 reach along its periodic axes (the caller checks), so
// that no node reaches two images of one node, nor its own.
Images periodic_images(std::span<const double> x, const PeriodicBox& box, double reach);

// The images' motion in a deforming cell: per ghost node of a rank (distributed ghosts and
// images alike, in local order), the image's offset S (zero for a ghost that is not an image).
struct CellMotion {
  double strain_rate = 0;
  std::vector<double> ghost_shift;  // 3 per ghost
  // After the halo exchange has copied the sources' u and v into the ghosts (first_ghost: the
  // index of the first ghost): adds edot t S and edot S to the images'.
  void move_images(double* u, double* v, std::size_t first_ghost, double time) const;
};

}  // namespace peridot::neighbor
