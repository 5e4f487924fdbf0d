// Pseudo-inverse and null-space projector of a task Jacobian J (R x 8), from an SVD.
//
// Consumes: J, and the tolerance / damping settings of ControllerParams.
// Produces: J^+ (8 x R), the projector N = I8 - J^+ J onto N(J), the numerical rank and the
// extreme singular values.
//
// controller-notes.md erratum 7: a pseudo-inverse never comes from inverting J J^T. Singular
// values at or below max(abs_tolerance, rel_tolerance * sigma_max) are treated as zero, so a
// rank-deficient J (J1 = 0 without obstacles) gives J^+ = 0 and N = I exactly. With
// damping lambda > 0 the kept singular values are inverted as sigma / (sigma^2 + lambda^2)
// (damped least squares), and N = I - J^+ J is then no longer an exact projector.
#pragma once
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "tandem/controller/types.hpp"

namespace tandem::controller {

struct PinvSettings {
  double abs_tolerance = 1e-9;   // [same unit as J] singular values <= this are zero
  double rel_tolerance = 1e-12;  // [-] ... or <= rel_tolerance * sigma_max
  double damping = 0.0;          // [same unit as J] lambda of damped least squares; 0 = off
};

template <int R>
struct PinvResult {
  Eigen::Matrix<double, 8, R> pinv = Eigen::Matrix<double, 8, R>::Zero();
  Matrix8 projector = Matrix8::Identity();  // I8 - pinv * J
  int rank = 0;
  double sigma_max = 0.0;
  double sigma_min = 0.0;  // smallest singular value (of all R, kept or not)
};

template <int R>
PinvResult<R> pseudo_inverse(const Eigen::Matrix<double, R, 8>& J, const PinvSettings& s) {
  static_assert(R >= 1 && R <= 8, "task Jacobians are wide: R <= 8");
  PinvResult<R> out;
  if constexpr (R == 1) {
    // One row: the SVD is sigma = |J|, v = J^T / sigma, u = 1. Same rule, no iteration.
    const double sigma = J.norm();
    out.sigma_max = out.sigma_min = sigma;
    const double tol = s.abs_tolerance > s.rel_tolerance * sigma ? s.abs_tolerance : s.rel_tolerance * sigma;
    if (!(sigma > tol)) return out;
    const Vector8 v = J.transpose() / sigma;
    const double inv = s.damping > 0.0 ? sigma / (sigma * sigma + s.damping * s.damping) : 1.0 / sigma;
    const double keep = s.damping > 0.0 ? sigma * sigma / (sigma * sigma + s.damping * s.damping) : 1.0;
    out.pinv = v * inv;
    out.projector.noalias() -= keep * (v * v.transpose());
    out.rank = 1;
    return out;
  } else {
    if ((J.array() == 0.0).all()) return out;
    // Rows exactly orthogonal in floating point (task 4: J_gamma2 has no heading entries, and
    // e4, e8): the SVD is known in closed form, sigma_i = |row_i|, v_i = row_i / sigma_i.
    bool orthogonal_rows = true;
    for (int i = 0; i < R && orthogonal_rows; ++i)
      for (int k = i + 1; k < R; ++k)
        if (J.row(i).dot(J.row(k)) != 0.0) {
          orthogonal_rows = false;
          break;
        }
    if (orthogonal_rows) {
      Eigen::Matrix<double, R, 1> sigma;
      for (int i = 0; i < R; ++i) sigma(i) = J.row(i).norm();
      out.sigma_max = sigma.maxCoeff();
      out.sigma_min = sigma.minCoeff();
      const double rel = s.rel_tolerance * out.sigma_max;
      const double tol = s.abs_tolerance > rel ? s.abs_tolerance : rel;
      for (int i = 0; i < R; ++i) {
        if (!(sigma(i) > tol)) continue;
        const Vector8 v = J.row(i).transpose() / sigma(i);
        const double inv = s.damping > 0.0 ? sigma(i) / (sigma(i) * sigma(i) + s.damping * s.damping) : 1.0 / sigma(i);
        const double keep = s.damping > 0.0 ? sigma(i) * sigma(i) / (sigma(i) * sigma(i) + s.damping * s.damping) : 1.0;
        out.pinv.col(i) = v * inv;
        out.projector.noalias() -= keep * (v * v.transpose());
        ++out.rank;
      }
      return out;
    }
    // SVD through a QR of J^T: J^T = Q Rt (Q: 8 x R orthonormal, Rt: R x R upper triangular),
    // Rt = U S V^T (Jacobi, R x R), so J = V S (Q U)^T, J^+ = (Q U) S^+ V^T and
    // N = I - sum_i w_i w_i^T over the kept singular values, w_i = (Q U) e_i. The singular
    // values of Rt are exactly those of J (Q is orthonormal); no J J^T is ever formed.
    const Eigen::HouseholderQR<Eigen::Matrix<double, 8, R>> qr(J.transpose());
    const Eigen::Matrix<double, R, R> Rt =
        qr.matrixQR().template topRows<R>().template triangularView<Eigen::Upper>();
    const Eigen::Matrix<double, 8, R> Q = qr.householderQ() * Eigen::Matrix<double, 8, R>::Identity();
    // GCC 12 reports Eigen's fixed-size singular-value storage as maybe-uninitialized here; it
    // is written by the SVD before any read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
    const Eigen::JacobiSVD<Eigen::Matrix<double, R, R>> svd(Rt, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    out.sigma_max = sv(0);
    out.sigma_min = sv(R - 1);
    const double rel = s.rel_tolerance * out.sigma_max;
    const double tol = s.abs_tolerance > rel ? s.abs_tolerance : rel;
#pragma GCC diagnostic pop
    const Eigen::Matrix<double, 8, R> W = Q * svd.matrixU();
    const auto& V = svd.matrixV();
    for (int i = 0; i < R; ++i) {
      const double sigma = sv(i);
      if (!(sigma > tol)) break;  // singular values are sorted in decreasing order
      const double inv = s.damping > 0.0 ? sigma / (sigma * sigma + s.damping * s.damping) : 1.0 / sigma;
      const double keep = s.damping > 0.0 ? sigma * sigma / (sigma * sigma + s.damping * s.damping) : 1.0;
      out.pinv.noalias() += (W.col(i) * inv) * V.col(i).transpose();
      out.projector.noalias() -= keep * (W.col(i) * W.col(i).transpose());
      ++out.rank;
    }
    return out;
  }
}

}  // namespace tandem::controller
