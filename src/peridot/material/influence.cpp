#include <cmath>

#include "peridot/material/material.hpp"

namespace peridot {

double influence(Influence kind, double r, double horizon) {
  switch (kind) {
    case Influence::Constant:
      return 1.0;
    case Influence::Linear:
      return 1.0 - r / horizon;
    case Influence::Inverse:
      return horizon / r;
    case Influence::Gaussian:
      return std::exp(-(r / horizon) * (r / horizon));
  }
  return 1.0;
}

double influence_moment(Influence kind, int n, double horizon) {
  const double d = std::pow(horizon, n + 1);
  switch (kind) {
    case Influence::Constant:
      return d / (n + 1);
    case Influence::Linear:
      return d / ((n + 1) * (n + 2));
    case Influence::Inverse:
      return d / n;
    case Influence::Gaussian: {
      // int_0^1 exp(-x^2) x^n dx by composite Simpson (smooth integrand: 1e-14 accurate).
      const int steps = 2000;
      double sum = 0;
      for (int k = 0; k <= steps; ++k) {
        const double x = static_cast<double>(k) / steps;
        const double w = (k == 0 || k == steps) ? 1 : (k % 2 ? 4 : 2);
        sum += w * std::exp(-x * x) * std::pow(x, n);
      }
      return d * sum / (3.0 * steps);
    }
  }
  return d / (n + 1);
}

}  // namespace peridot
