#pragma once
// The J-integral around a crack tip of a run's frame (`peridot post jintegral`): 2D (plane
// stress, plane strain), or a 3D plate with a straight through crack front along z, J averaged
// through the thickness.
//
// The classical J on continuum fields, as an equivalent domain integral (Shih, Moran & Nakamura
// 1986) over an annulus r_in < r < r_out about the tip, in crack axes (x1 along the crack's
// direction of growth, x2 normal to it):
//
//   J = Σ_i [σ_kj u_k,1 − W δ_1j] q,_j A_i,   q = 1 (r ≤ r_in), (r_out − r)/(r_out − r_in), 0,
//
// summed over the nodes i of the annulus (A_i = V_i / thickness), so J is per unit thickness
// (J/m², N/m). The domain form needs no crack-face term for straight traction-free faces, and
// it averages over the annulus instead of sampling a contour: robust on meshfree nodes.
//
// - u,1: the correspondence (least-squares) gradient of the displacements at node i,
//   ∇u = (Σ_j (u_j − u_i) ⊗ ξ_ij V_j) K⁻¹ with K = Σ_j ξ_ij ⊗ ξ_ij V_j, over the neighbours j
//   within the gradient radius (the horizon by default; influence 1). It is exact for linear
//   fields, whatever the neighbourhood's shape. A pair is left out when the crack separates
//   it: its reference segment crosses a pre-crack of the deck, or its current stretch exceeds
//   the open stretch (the material's critical stretch: a bond stretched beyond it has broken,
//   so the pair straddles an open crack, grown or pre-cut).
// - σ: Hooke's law of the isotropic solid in plane stress or plane strain, ε = sym ∇u,
//   W = σ : ε / 2 (in-plane; σ33 ε33 = 0 in both cases).
// - E and ν: the deck's material of the block at the tip. Two of bulk, shear, Young's modulus
//   and Poisson's ratio; the bond-based model 'pmb' fixes ν (1/3 in plane stress, 1/4 in plane
//   strain). Peridot's 2D LPS and PMB take these as the 3D solid's moduli in the plane.
//
// In 3D the gradient is the full 3x3 one, σ is Hooke's in 3D, q depends on the in-plane distance
// from the front only (q,3 = 0), and the sum over the annulus' nodes (V_i / B, B the plate's
// thickness) is the through-thickness average of J (Shih et al.'s domain form with a q constant
// through the thickness).
//
// J is reliable for annuli whose inner radius is at least 2δ (the PD fields within a horizon
// or two of the tip are not the continuum's); the deck's horizon sets the limit, and
// r_in < 2δ is an error. K = √(J E′), E′ = E (plane stress), E / (1 − ν²) (plane strain).
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"

namespace peridot::post {

// The fields J needs, of one frame: reference positions (3n, interleaved), displacements (3n),
// node volumes (n); the dimension (2: nodes at z = 0). Cracks: pre-crack parallelograms
// (corner, edge1, edge2) as in the deck; a 2D trace [a, b] is segment(a, b).
struct JFields {
  std::vector<double> positions, displacement, volume;
  int dimension = 2;
  std::vector<std::array<Vec3, 3>> cracks;
  static std::array<Vec3, 3> segment(Vec3 a, Vec3 b);
};

struct JMaterial {
  double youngs = 0, poisson = 0;  // Pa, –
  bool plane_strain = false;       // 2D: the plane state; 3D: E' = E / (1 − ν²) for K when true
  double thickness = 1;            // m: A_i = V_i / thickness (3D: the plate's, J its average)
};

struct JOptions {
  Vec3 tip;                       // the crack tip (reference position)
  double radius = 0;              // r_out, m
  double inner = 0;               // r_in, m; 0: radius / 2
  Vec3 direction{1, 0, 0};        // the crack's direction of growth, in the plane
  double gradient_radius = 0;     // 0: the horizon
  double open_stretch = 0;        // 0: the material's critical stretch (none: +inf)
  double min_inner_horizons = 2;  // r_in must be at least this many horizons
  int frame = -1;                 // frame index; -1: the last
  bool smooth_q = true;  // q = 1 - 3t^2 + 2t^3, t = (r - r_in)/(r_out - r_in); false: linear
  std::optional<double> youngs;   // overrides of the deck's material
  std::optional<double> poisson;  //
  std::optional<bool> plane_strain;
};

struct JResult {
  double j = 0;                 // J/m²
  double k = 0;                 // √(J E′), Pa √m
  double e_prime = 0;           // Pa
  double inner = 0, outer = 0;  // the annulus, m
  std::size_t nodes = 0;        // nodes in the annulus (q,j ≠ 0)
  std::size_t singular = 0;     // of them, left out: too few neighbours for a gradient
  std::size_t cut_pairs = 0;    // gradient pairs left out: across a pre-crack or open
  double time = 0;              // of the frame (run folders)
  int frame = 0;                //
  double horizon = 0;           // what the run's deck gave (run folders)
  JMaterial material;           // what was used
};

// J of given fields. gradient_radius and open_stretch must be set (> 0; open_stretch may be
// +inf); InputError for a tip with no node within the gradient radius or an empty annulus.
JResult jintegral(const JFields& fields, const JMaterial& material, const JOptions& opt);

// J of a frame of a run's output folder (fields.pvd, run.json's record of the model): the
// material at the tip, the horizon, the plane and the pre-cracks from the record. InputError (exit
// 2) for a folder with no frame, a tip outside the body (in the plane), r_in < 2δ, r_in ≥ r_out.
// 3D: the thickness B is the nodes' extent along z plus a spacing; E′ plane strain unless told.
JResult jintegral_of_run(const std::filesystem::path& out_dir, const JOptions& opt);

// E and ν from a material's moduli (any two of K, G, E, ν; for 'pmb' E or K, ν fixed by the
// plane): what jintegral_of_run uses. Absent moduli are nullopt. InputError when not two.
std::array<double, 2> youngs_and_poisson(const std::string& model, std::optional<double> bulk,
                                         std::optional<double> shear, std::optional<double> youngs,
                                         std::optional<double> poisson, bool plane_strain);

}  // namespace peridot::post
