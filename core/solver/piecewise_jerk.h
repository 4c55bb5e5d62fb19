#pragma once

#include <array>
#include <vector>

#include "core/common/result.h"
#include "core/solver/qp_solver.h"

namespace apfplan {

/// The piecewise-jerk problem shared by the path QP (x = l, x' = l', x'' = l'' over stations
/// spaced `delta` metres, Eq. 21) and the speed QP (x = s, x' = v, x'' = a over steps of
/// `delta` seconds, Eq. 26), after Apollo's piecewise_jerk_problem: the third derivative is
/// constant between consecutive points. It knows nothing of obstacles; the caller turns the
/// world into bounds and weights.
///
/// Cost:  sum_i w_x_ref[i] (x_i - x_ref[i])^2 + w_dx x'_i^2 + w_ddx x''_i^2
///      + sum_{i<n-1} w_dddx ((x''_{i+1} - x''_i) / delta)^2
///      + w_dx_ref sum_i (x'_i - dx_ref)^2
/// Constraints: the start state (x_0, x'_0, x''_0) = init exactly; continuity
///   x'_{i+1} = x'_i + delta (x''_i + x''_{i+1}) / 2
///   x_{i+1}  = x_i + delta x'_i + delta^2 x''_i / 3 + delta^2 x''_{i+1} / 6;
/// per-point bounds on x, x', x''; |x''_{i+1} - x''_i| <= dddx_max delta.
struct PiecewiseJerkSpec {
  int n = 0;                                 ///< number of points, >= 2
  double delta = 0.0;                        ///< spacing, > 0
  std::array<double, 3> init{};              ///< x_0, x'_0, x''_0
  std::vector<double> x_lower, x_upper;      ///< size n
  std::vector<double> dx_lower, dx_upper;    ///< size n
  std::vector<double> ddx_lower, ddx_upper;  ///< size n
  double dddx_max = 0.0;
  std::vector<double> x_ref, w_x_ref;  ///< size n (weights >= 0)
  double w_dx = 0.0, w_ddx = 0.0, w_dddx = 0.0;
  double dx_ref = 0.0, w_dx_ref = 0.0;
};

/// Whether a warm start (of an earlier cycle's solve) has the shape of `spec`'s QP: 3 n values.
inline bool warm_start_fits(const QpWarmStart& w, const PiecewiseJerkSpec& spec) {
  return w.x.size() == 3 * static_cast<Eigen::Index>(spec.n);
}

/// Ok, or one line naming the first thing wrong with the spec (sizes, n < 2, delta <= 0,
/// negative or non-finite weights, non-finite init). Bounds may be infinite; dddx_max may be +inf.
Status check_piecewise_jerk_spec(const PiecewiseJerkSpec& spec);

/// Variables are interleaved per point, [x_0, x'_0, x''_0, x_1, ...], so that P and the
/// constraint matrices are banded (the fast back end relies on it). The start state enters as
/// three rows of A_eq; the bounds of point 0 are dropped (the start state fixes it).
/// P is the Hessian of the cost above (both triangles), q its gradient at 0, the constant
/// sum w_x_ref x_ref^2 + ... dropped, so the cost equals 1/2 x'Px + q'x + const.
/// Rows: A_eq = [3 start rows; per interval i: velocity row, position row], A_in = n - 1
/// jerk rows x''_{i+1} - x''_i in [-dddx_max delta, dddx_max delta].
/// A spec that fails check_piecewise_jerk_spec gives an empty problem (solvers: kInvalidInput).
QpProblem build_piecewise_jerk_qp(const PiecewiseJerkSpec& spec);

/// A necessary condition for the QP to be feasible, in O(n): the intervals of x, x', x'' that
/// the rows of build_piecewise_jerk_qp leave, each row projected on each of its variables
/// (interval propagation, as HC4 does it), one sweep from the start forward and one back, so
/// each interval holds every feasible value. false: some interval is empty, and no solution
/// exists.
bool piecewise_jerk_reachable(const PiecewiseJerkSpec& spec);

struct PiecewiseJerkSolution {
  std::vector<double> x, dx, ddx;
};

PiecewiseJerkSolution unpack_piecewise_jerk(const PiecewiseJerkSpec& spec,
                                            const Eigen::VectorXd& solution);

/// Largest violation of any constraint of the spec by the solution (0 when feasible), for tests:
/// start state, continuity, bounds of points 1..n-1, jerk. +inf on a size mismatch or NaN.
double piecewise_jerk_violation(const PiecewiseJerkSpec& spec, const PiecewiseJerkSolution& sol);

}  // namespace apfplan
