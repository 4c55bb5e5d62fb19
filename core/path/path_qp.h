#pragma once

#include <limits>
#include <vector>

#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/path/guide_line.h"
#include "core/solver/piecewise_jerk.h"
#include "core/solver/qp_solver.h"

namespace apfplan {

/// The lateral path l(s) the QP returns, at the corridor stations.
struct LateralPath {
  std::vector<double> s, l, dl, ddl;
  bool empty() const { return s.empty(); }
  /// Linear interpolation between stations (l, l', l'' by order 0..2); constant beyond.
  double eval(double station, int order = 0) const;
  /// eval(station, 0), bit for bit, for a run of nearby stations: `segment` (start at 0) keeps
  /// the interval of the last call, so that a station in it needs no search.
  double eval_near(double station, std::size_t& segment) const;
};

struct PathQpResult {
  QpStatus status = QpStatus::kNotRun;
  LateralPath path;
  int iterations = 0;
  QpWarmStart warm_start;  ///< the solution, to start the next cycle's solve from
};

/// The path QP of Eq. 21 on the piecewise-jerk builder: smoothness w6 l'^2 + w7 l''^2 +
/// w8 l'''^2, the guide-line term, the start state, the corridor as bounds on l, |l'| <=
/// dl_max, l'' within the vehicle's curvature limit less the reference curvature (kappa ~
/// kappa_ref + l'' for small l and l'), |l'''| <= dddl_max.
class PathQp {
 public:
  /// ddl_comfort: a bound on the lateral motion's own curvature [1/m] (infinite: none). Each
  /// l'' bound is then pulled to within ddl_comfort of -kappa_ref (so that |kappa_ref + l''|
  /// stays within it), never past 0: it never asks the path to bend where the road bends.
  explicit PathQp(const PathQpParams& params,
                  double ddl_comfort = std::numeric_limits<double>::infinity())
      : params_(params), ddl_comfort_(ddl_comfort) {}

  /// kappa_ref[i]: reference-line curvature at corridor station i.
  PiecewiseJerkSpec make_spec(const Corridor& corridor, const GuideReference& guide,
                              const PathStart& start, const std::vector<double>& kappa_ref) const;

  PathQpResult solve(QpSolver& solver, const Corridor& corridor, const GuideReference& guide,
                     const PathStart& start, const std::vector<double>& kappa_ref,
                     const QpWarmStart* warm_start) const;

 private:
  PathQpParams params_;
  double ddl_comfort_;
};

/// A necessary condition for the path QP to be feasible: some l(s) that starts at start.l and
/// keeps |l'| <= dl_max can stay inside the corridor at every station (forward reachability,
/// each interval grown by dl_max times the station spacing). Where it fails the QP is
/// infeasible, and the solver need not find that out by iterating (an infeasible interior-
/// point solve runs to its cap: tens of ms on a corridor that weaves between dense traffic).
bool corridor_traversable(const Corridor& corridor, double start_l, double dl_max);

/// Reading 58 (path_qp.start_funnel): a start outside the corridor (beside its first station's
/// interval) widens the bounds from the start back to the corridor along a rest-to-rest move of
/// bang-bang jerk, 10 % longer than lateral_move_distance allows, so that the QP can leave where
/// the ego is.
void widen_to_start(PiecewiseJerkSpec& spec, const Corridor& corridor, double start_l,
                    double ddl_max, double dddl_max);

/// The DP path sampled at the given stations: the fallback when the QP fails.
LateralPath sample_dp_path(const DpPath& dp, const std::vector<double>& stations);

/// The shortest distance along s in which a lateral move of d [m] from rest to rest fits with
/// |l''| <= ddl_max [1/m] and |l'''| <= dddl_max [1/m^2] (time-optimal in s: jerk at its
/// bound, l'' held at its bound while it binds). Without the l'' bound it is the bang-bang
/// (32 d / J)^(1/3); with it, 2 (u + A/J), u = (sqrt((A/J)^2 + 4 d / A) - A/J) / 2 [m].
double lateral_move_distance(double d, double ddl_max, double dddl_max);

}  // namespace apfplan
