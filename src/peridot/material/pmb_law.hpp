#pragma once
// The PMB bond law, written once: the stretch, the force scalar and the stored energy of one
// directed bond i -> j, for R = double and for R = simd::Vec8 (8 AVX-512 lanes). The PMB kernels
// (plain and AVX-512 in pmb.cpp, the general kernel in pmb_general.cpp, EMU's bonds in
// pmb_inelastic.cpp) and the reference of tests/unit/material/test_pmb.cpp evaluate the law through
// these functions, so that every path performs the same operations in the same order; the files
// are compiled with -ffp-contract=off, so nothing is fused behind their back.
//   s = (|y| - |xi|) / |xi|                         (stretch)
//   s = madd(-s_T, |xi|, |y| - |xi|) / |xi|          (with a thermal strain s_T)
//   t = ((c s) / |y|) V_j,   f_i += t y              (force; c the weighted micromodulus)
//   q = (((c/4) s) s) |xi|,  W_i += q V_j            (node i's share of the bond's energy)
#include "peridot/core/simd.hpp"

namespace peridot::pmb_law {

template <class R>
inline R stretch(R r, R r0) {
  return (r - r0) / r0;
}

template <class R>
inline R stretch(R r, R r0, R strain0) {
  using simd::madd;
  return madd(-strain0, r0, r - r0) / r0;
}

template <class R>
inline R force(R c, R s, R r, R V) {
  return c * s / r * V;
}

template <class R>
inline R energy(R c, R s, R r0) {
  return c * R(0.25) * s * s * r0;
}

}  // namespace peridot::pmb_law
