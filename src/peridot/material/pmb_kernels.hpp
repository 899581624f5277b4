#pragma once
// What the PMB kernels of pmb.cpp, pmb_general.cpp and pmb_avx2.cpp share (internal to
// material/): the kernels' arguments and the energy a breaking bond takes away.
// Both files are compiled with -ffp-contract=off (src/CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "peridot/core/simd.hpp"
#include "peridot/material/pmb.hpp"

namespace peridot::pmb_detail {

// Energy that leaves with a breaking bond (q its energy term at s(n+1)), consistent with
// velocity Verlet's trapezoidal work: 1/4 c s(n) s(n+1) |xi| V_j, where s(n) comes from
// u(n) = u(n+1) - dt v(n+1/2).
inline double breaking_loss(const double* Vel, double step_dt, std::size_t i, std::size_t j,
                            double ex, double ey, double ez, double r, double r0, double s,
                            double q) {
  using simd::madd;
  const double de =
      step_dt *
      madd(Vel[3 * j + 2] - Vel[3 * i + 2], ez,
           madd(Vel[3 * j] - Vel[3 * i], ex, (Vel[3 * j + 1] - Vel[3 * i + 1]) * ey)) /
      r;
  return q * (s - de / r0) / s;
}

struct KernelArgs {
  const double* __restrict X;
  const double* __restrict U;
  const double* __restrict V;
  const std::uint64_t* __restrict off;
  const std::uint32_t* __restrict nb;
  const std::uint16_t* __restrict blk;
  std::uint8_t* __restrict intact;
  double* __restrict F;
  double* __restrict W;
  double* __restrict D;
  const double* __restrict Vel;
  double step_dt;
  double c, s0;
  const BondPairs* pairs;
};

// A bond failing at stretch s(n+1) takes 1/4 c s(n) s(n+1) |xi| V_j per directed bond: the
// energy that velocity Verlet's trapezoidal work took from it (its energy at s(n+1) would
// over-count by the fraction ds/s0). s(n) comes from u(n) = u(n+1) - dt v(n+1/2), v being the
// mid-step velocity during the force evaluation; this returns s(n)/s(n+1).
inline double previous_stretch_ratio(const KernelArgs& a, std::size_t i, std::size_t j, double ex,
                                     double ey, double ez, double r, double r0) {
  const double* v = a.Vel;
  const double de = a.step_dt *
                    ((v[3 * j] - v[3 * i]) * ex + (v[3 * j + 1] - v[3 * i + 1]) * ey +
                     (v[3 * j + 2] - v[3 * i + 2]) * ez) /
                    r;
  return 1.0 - de / (r - r0);
}

struct GeneralArgs {
  const double* __restrict X;
  const double* __restrict U;
  const double* __restrict Vel;
  const std::uint64_t* __restrict off;
  const std::uint32_t* __restrict nb;
  const std::uint16_t* __restrict blk;
  std::uint8_t* __restrict intact;
  const float* __restrict S;  // bond weights, or null
  double* __restrict F;
  double* __restrict W;
  double* __restrict D;
  double step_dt, c, s0;
  const BondPairs* pairs;
  const SillingAskari* sa;
  const double* __restrict XV;  // PmbRows: (x, y, z, V) rows
  const double* __restrict US;  // (u, v, w, s0) rows
};

// The vector kernels' per-thread bond buffer (pmb_avx512, general_avx512 and their AVX2 twins):
// per node of a group, `arrays` arrays of `stride` doubles, stride being the longest family of
// [begin, end) rounded up to the lane count, the whole aligned to the vector width.
template <int Lanes>
class LaneBuffer {
 public:
  static std::size_t stride(const std::uint64_t* off, std::size_t begin, std::size_t end) {
    std::uint64_t longest = 0;
    for (std::size_t i = begin; i < end; ++i) longest = std::max(longest, off[i + 1] - off[i]);
    return (longest + Lanes - 1) / Lanes * Lanes;
  }
  explicit LaneBuffer(std::size_t doubles) : storage_(doubles + Lanes) {}
  double* data() {
    constexpr std::uintptr_t kBytes = Lanes * sizeof(double);
    return reinterpret_cast<double*>(
        (reinterpret_cast<std::uintptr_t>(storage_.data()) + kBytes - 1) & ~(kBytes - 1));
  }

 private:
  std::vector<double> storage_;
};

// Pass 2 of the vector kernels (pmb_avx512, general_avx512 and their AVX2 twins): the force
// (and energy) sums of the Group nodes i0 .. i0 + members - 1, each in its bonds' order. Over
// the bonds all of a full group have, the nodes' additions are interleaved, so that one node's
// chain of dependent fmas (latency bound) overlaps the others'. Node l's buffer starts at
// buf + stride * arrays * l and holds, stride doubles apart, the bonds' force scalars t, the
// bond vectors' x, y, z and, with Energy, their energy terms: one array to add, or (Products)
// two to multiply, q and V_j. len[l] is node l's bond count.
template <int Group, bool Energy, bool Products>
inline void sum_group(const double* buf, std::size_t stride, int arrays, const int* len,
                      int members, std::size_t i0, double* __restrict F, double* __restrict W) {
  double fx[Group] = {}, fy[Group] = {}, fz[Group] = {}, w[Group] = {};
  auto add = [&](int l, int q) {
    const double* tb = buf + stride * arrays * l;
    fx[l] = std::fma(tb[q], tb[stride + q], fx[l]);
    fy[l] = std::fma(tb[q], tb[2 * stride + q], fy[l]);
    fz[l] = std::fma(tb[q], tb[3 * stride + q], fz[l]);
    if constexpr (Energy && Products)
      w[l] = std::fma(tb[4 * stride + q], tb[5 * stride + q], w[l]);
    else if constexpr (Energy)
      w[l] += tb[4 * stride + q];
  };
  int common = 0;
  if (members == Group) {
    common = *std::min_element(len, len + Group);
    for (int q = 0; q < common; ++q)
      for (int l = 0; l < Group; ++l) add(l, q);
  }
  for (int l = 0; l < members; ++l) {
    for (int q = common; q < len[l]; ++q) add(l, q);
    const std::size_t i = i0 + l;
    F[3 * i] = fx[l];
    F[3 * i + 1] = fy[l];
    F[3 * i + 2] = fz[l];
    if constexpr (Energy) W[i] = w[l];
  }
}

#ifdef PERIDOT_SIMD_AVX2
// pmb_avx2.cpp: the plain kernel of pmb.cpp (pmb_avx512's layout) in AVX2 lanes, bitwise its
// scalar path; XV, US the PmbRows.
void pmb_avx2(const KernelArgs& a, const double* XV, const double* US, std::size_t begin,
              std::size_t end, bool energy);
// pmb_avx2.cpp: the general kernel's cases without thermal strain and energy criterion in AVX2
// lanes, bitwise those of pmb_forces_general_scalar.
void general_avx2(const GeneralArgs& a, std::size_t begin, std::size_t end, bool energy);
#endif

}  // namespace peridot::pmb_detail
