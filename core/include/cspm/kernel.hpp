// Kernel interface: smoothing function W(r, h) and its radial derivative, normalised in Dim.
// The paper uses the cubic B-spline (METHOD.md section 4); others are plugins too.
#pragma once

#include <cspm/types.hpp>

namespace cspm {

template <int Dim>
class Kernel {
 public:
  virtual ~Kernel() = default;
  /// Support radius in units of h: W(r, h) = 0 for r >= support() * h.
  virtual double support() const = 0;
  /// For n pairs: w[k] = W(r[k], h[k]) and dwdr[k] = dW/dr(r[k], h[k]).
  virtual void evaluate(const double* r, const double* h, double* w, double* dwdr,
                        Index n) const = 0;

  double w(double r, double h) const {
    double w, dw;
    evaluate(&r, &h, &w, &dw, 1);
    return w;
  }
  double dwdr(double r, double h) const {
    double w, dw;
    evaluate(&r, &h, &w, &dw, 1);
    return dw;
  }
};

}  // namespace cspm
