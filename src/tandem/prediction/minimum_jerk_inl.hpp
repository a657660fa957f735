#pragma once
// Template implementation of brent_minimize (included by minimum_jerk.hpp).

#include <cmath>

namespace tandem::prediction {

template <class F>
double brent_minimize(F&& f, double a, double b, double tol, int max_iter, double& fx, int& evals,
                      bool& converged) noexcept {
  // Brent (1973), "Algorithms for Minimization without Derivatives", procedure localmin.
  constexpr double kGold = 0.3819660112501051;     // (3 − √5) / 2
  constexpr double kEps = 1.4901161193847656e-08;  // √(machine epsilon)
  double x = a + kGold * (b - a), w = x, v = x;
  double fxv = f(x);
  ++evals;
  double fw = fxv, fv = fxv;
  double d = 0.0, e = 0.0;
  converged = false;
  for (int it = 0; it < max_iter; ++it) {
    const double m = 0.5 * (a + b);
    const double tol1 = kEps * std::abs(x) + tol / 3.0;
    const double tol2 = 2.0 * tol1;
    if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) {
      converged = true;
      break;
    }
    bool golden = true;
    if (std::abs(e) > tol1) {  // try a parabola through x, w, v
      double r = (x - w) * (fxv - fv);
      double q = (x - v) * (fxv - fw);
      double pp = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) pp = -pp;
      q = std::abs(q);
      r = e;
      e = d;
      if (std::abs(pp) < std::abs(0.5 * q * r) && pp > q * (a - x) && pp < q * (b - x)) {
        d = pp / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = (x < m ? b : a) - x;
      d = kGold * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d > 0.0 ? tol1 : -tol1);
    const double fu = f(u);
    ++evals;
    if (fu <= fxv) {
      if (u < x)
        b = x;
      else
        a = x;
      v = w;
      fv = fw;
      w = x;
      fw = fxv;
      x = u;
      fxv = fu;
    } else {
      if (u < x)
        a = u;
      else
        b = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  fx = fxv;
  return x;
}

}  // namespace tandem::prediction
