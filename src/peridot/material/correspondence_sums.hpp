#pragma once
// What the correspondence material's files share (correspondence.cpp: the model and its forces;
// correspondence_setup.cpp: the shape tensors' check, the stable time step and the statistical
// strength): a node's bond sums, its shape tensor and small vector helpers.
#include <cstddef>

#include "peridot/material/classical.hpp"

namespace peridot::correspondence {

using classical::Mat3;

// A shape tensor is singular when det(K) / (tr(K)/d)^d falls below this (d the dimension).
inline constexpr double kSingular = 1e-8;

// Reference bond i -> j and its relative displacement eta = u_j - u_i (y = xi + eta).
inline void bond_vectors(const double* X, const double* U, std::size_t i, std::size_t j, double* xi,
                         double* eta) {
  for (int d = 0; d < 3; ++d) {
    xi[d] = X[3 * j + d] - X[3 * i + d];
    eta[d] = U[3 * j + d] - U[3 * i + d];
  }
}

// Sums of a node's bonds: K (xx, yy, zz, xy, yz, xz), N = sum q eta (x) xi (row-major) and Q, so
// that H = F - I = N K^-1 (sum q y (x) xi = K + N): no displacement gives exactly H = 0.
struct Sums {
  double K[6] = {0, 0, 0, 0, 0, 0};
  double N[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double Q = 0;  // sum q
  void add(double q, const double* xi, const double* eta) {
    Q += q;
    const double a = q * xi[0], b = q * xi[1], c = q * xi[2];
    K[0] += a * xi[0];
    K[1] += b * xi[1];
    K[2] += c * xi[2];
    K[3] += a * xi[1];
    K[4] += b * xi[2];
    K[5] += a * xi[2];
    for (int r = 0; r < 3; ++r) {
      N[3 * r] += eta[r] * a;
      N[3 * r + 1] += eta[r] * b;
      N[3 * r + 2] += eta[r] * c;
    }
  }
};

// K^-1 of the sums (dimension d; in 2D the in-plane block, K^-1_zz = 0) and H = N K^-1; false,
// K^-1 = 0 and H = 0 when K is singular.
inline bool shape_of(const Sums& s, int d, Mat3& Kinv, Mat3& H) {
  const double* k = s.K;
  const Mat3 K = {{k[0], k[3], k[5], k[3], k[1], k[4], k[5], k[4], k[2]}};
  bool ok;
  if (d == 3) {
    const double det = classical::det(K), t = (k[0] + k[1] + k[2]) / 3.0;
    ok = t > 0 && det > kSingular * t * t * t;
    if (ok) Kinv = classical::inverse(K, det);
  } else {
    const double det = k[0] * k[1] - k[3] * k[3], t = 0.5 * (k[0] + k[1]);
    ok = t > 0 && det > kSingular * t * t;
    if (ok) Kinv = {{k[1] / det, -k[3] / det, 0, -k[3] / det, k[0] / det, 0, 0, 0, 0}};
  }
  if (!ok) {
    Kinv = {{0, 0, 0, 0, 0, 0, 0, 0, 0}};
    H = Kinv;
    return false;
  }
  const Mat3 N = {{s.N[0], s.N[1], s.N[2], s.N[3], s.N[4], s.N[5], s.N[6], s.N[7], s.N[8]}};
  H = classical::mul(N, Kinv);
  return true;
}

// out += s A v.
inline void matvec_add(const double* A, const double* v, double s, double* out) {
  for (int r = 0; r < 3; ++r)
    out[r] += s * (A[3 * r] * v[0] + A[3 * r + 1] * v[1] + A[3 * r + 2] * v[2]);
}

inline double dot3(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace peridot::correspondence
