#pragma once

#include <algorithm>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/geometry/box.h"
#include "core/params/params.h"

namespace apfplan {

/// The ego as the field sees it at the start of a planning cycle.
struct FieldEgo {
  double speed = 0.0;  ///< along the road [m/s]
  double accel = 0.0;  ///< along the road [m/s^2]
  double width = 1.9;  ///< [m]
};

/// The improved artificial potential field of PAPER.md Eqs. 5-13 over the SL plane:
///   U_APF(s, l, t) = U_rep(s, l) + U_b(l) + U_dyn(s, l, t)
/// U_rep sums the strip-leaf fields of the static obstacles, U_dyn the collision-risk fields of
/// the moving ones at their constant-velocity positions at time t, U_b is the road boundary.
///
/// Readings (each also in docs/readings.md):
/// - d is the distance from the point (a candidate ego centre) to the obstacle footprint
///   grown by half the ego width, not to the centroid: beside an obstacle d is then the lateral
///   gap the ego would keep, so the field constants set that gap directly, and a long truck is
///   as repulsive along its whole side as at its middle. Points inside that footprint have
///   U = +inf.
/// - (k_Mi/d - 1/d0) is clipped at 0: with k_Mi < 1 (a pedestrian) the paper's square would
///   grow again between k_Mi d0 and d0; clipped, U_rep is 0 beyond min(d0, k_Mi d0) and
///   decreasing inside, as a repulsive field must be.
/// - k_Mi = k_d(alpha) M_i / M_ref with M_i from Eq. 6 with v in km/h; alpha is measured in
///   the SL frame between +s (the ego's direction of travel) and the line from the point to
///   the obstacle centroid.
/// - U_b (Eq. 9) is infinite outside the road band shrunk by half the ego width. Its finite
///   part is measured to the boundaries of the lane that holds the point (apf.boundary =
///   lanes, default; reading: the paper's Fig. 5 says adaptive sampling "reduces the samples
///   around lane lines and obstacles", and so each lane centre becomes a well of U_b) or, as
///   the formula is written, to the road edges (apf.boundary = road), which drops only the
///   samples beside the road edges and obstacles (docs/readings.md).
/// - U_dyn's velocity term uses v_e0 = |v_ego - v_obs| and beta between that relative velocity
///   and the line from the point to the obstacle; it acts only for cos(beta) > 0 (closing in),
///   as Eq. 10 says; the acceleration term likewise only for cos(gamma) > 0.
class PotentialField {
 public:
  /// lane_edges: lane boundaries from the right road edge to the left one, increasing; with
  /// apf.boundary = lanes, U_b is measured to the edges of the lane holding the point (empty:
  /// the road edges l_lb, l_ub).
  PotentialField(const ApfParams& params, double l_lb, double l_ub, const FieldEgo& ego,
                 std::vector<PredictedObstacle> obstacles, std::vector<double> lane_edges = {});

  /// Eq. 6: M_i = m_i (1.566e-14 v^6.687 + 0.3345), v the relative speed in km/h.
  static double equivalent_mass(double mass_kg, double relative_speed_mps);
  /// Eq. 7: k_d = sin(alpha) + m_d for alpha in (0, pi/2), 1 + m_d otherwise.
  double distance_factor(double alpha) const;
  /// k_Mi = k_d M_i / M_ref of obstacle i (field order) for a point beside it (alpha = pi/2,
  /// k_d = 1 + m_d): what sets where the APF guide line settles inside the safe band.
  double k_mi_beside(std::size_t i) const { return sources_[i].mass_ratio * (1.0 + params_.m_d); }

  double u_rep(double s, double l) const;             ///< Eq. 7, static obstacles
  double u_b(double l) const;                         ///< Eq. 9 (+inf on a lane line for lanes)
  double u_dyn(double s, double l, double t) const;   ///< Eq. 10, moving obstacles at time t
  /// Eq. 10 of the moving obstacles i with only[i] (field order) alone (all when only has not
  /// one entry per obstacle).
  double u_dyn(double s, double l, double t, const std::vector<char>& only) const;
  /// The moving obstacles that u_dyn(s, l, t, only) sums, at one time t: their field order
  /// and centres, found once for the many points of that time (a column of the ST sampling
  /// grid) instead of at each.
  struct DynamicSlice {
    std::vector<std::size_t> index;
    std::vector<double> so, lo;
  };
  void dynamic_slice(double t, const std::vector<char>& only, DynamicSlice& out) const;
  /// u_dyn(s, l, t, only) of the slice's t and only, the same number bit for bit.
  double u_dyn(double s, double l, const DynamicSlice& slice) const;
  double u_apf(double s, double l, double t) const;   ///< the sum
  /// U_rep + U_dyn: what the obstacles alone contribute.
  double u_obstacles(double s, double l, double t) const;

  /// The obstacles that can count at station s and time t, whatever l: those u_rep and u_dyn
  /// do not skip at that s (within reach_s along it), and those in_obstacle does not skip with
  /// any extra up to `extra_max`, with their centres: found once for the many laterals of one
  /// station (a column of the SL grid) instead of at each, in field order.
  struct StationSlice {
    double s = 0.0, extra_max = 0.0;
    struct Near {
      std::size_t index;
      double so, lo;
    };
    std::vector<Near> statics, dynamics, solid;  ///< U_rep's, U_dyn's and in_obstacle's
  };
  void station_slice(double s, double t, double extra_max, StationSlice& out) const;
  /// u_apf(s, l, t), u_obstacles(s, l, t) and in_obstacle(s, l, t, extra) of the slice's s and
  /// t, the same answers bit for bit (extra at most the slice's extra_max).
  double u_apf(double l, const StationSlice& slice) const;
  double u_obstacles(double l, const StationSlice& slice) const;
  bool in_obstacle(double l, const StationSlice& slice, double extra = 0.0) const;

  /// The force -grad U_APF at (s, l, t), components along s and l. Analytic where the paper
  /// gives it (Eq. 8 for the distance terms, with k_Mi held fixed as there; the derivative of
  /// Eq. 9); the velocity and acceleration terms of U_dyn by central differences.
  Vec2 force(double s, double l, double t) const;

  /// True when (s, l) lies inside an obstacle footprint grown by half the ego width (plus
  /// `extra`), obstacles at time t; crossing obstacles are not path obstacles (see
  /// PredictedObstacle::crossing).
  bool in_obstacle(double s, double l, double t, double extra = 0.0) const;
  /// Each listed obstacle's extent along s over each half second of [0, t_max]
  /// (PredictedObstacle::s_range; a static one where it stands), widened by that obstacle's
  /// reach and a micrometre for the rounding of a track's interpolation: a point farther than
  /// that along s at a time of the bin is out of the obstacle's reach (the windows below).
  class ReachBins {
   public:
    ReachBins(const PotentialField& field, std::vector<std::size_t> index,
              const std::vector<double>& reach, double t_max);
    bool covers(double t) const { return t >= 0.0 && t <= t_max_; }
    /// The bin of a time it covers.
    int bin(double t) const { return std::clamp(static_cast<int>(t / kBin), 0, bins_ - 1); }
    /// Whether obstacle index()[k] can reach station s at a time of bin b.
    bool near(int b, std::size_t k, double s) const {
      const std::size_t at = static_cast<std::size_t>(b) * index_.size() + k;
      return !(s < s_lo_[at] || s > s_hi_[at]);
    }
    const std::vector<std::size_t>& index() const { return index_; }

   private:
    static constexpr double kBin = 0.5;  ///< [s]
    std::vector<std::size_t> index_;
    double t_max_;
    int bins_;
    std::vector<double> s_lo_, s_hi_;  ///< [bin * index_.size() + k] [m]
  };
  /// in_obstacle for points whose time is within [0, t_max], with extra at most extra_max: a
  /// point tests only the obstacles that can reach its s at about its time (ReachBins). The
  /// same answers as in_obstacle, bit for bit (for the RRT's many validity checks); a point
  /// outside the window is tested as in_obstacle tests it.
  class ObstacleWindow {
   public:
    ObstacleWindow(const PotentialField& field, double t_max, double extra_max);
    bool in_obstacle(double s, double l, double t, double extra = 0.0) const;

   private:
    const PotentialField& field_;
    double extra_max_;
    ReachBins bins_;  ///< of the obstacles that are not crossing
  };
  /// u_obstacles for points whose time is within [0, t_max]: a point evaluates only the moving
  /// obstacles whose field can reach its s at about its time (ReachBins). The same number as
  /// u_obstacles, bit for bit (for a guide line's stations).
  class FieldWindow {
   public:
    FieldWindow(const PotentialField& field, double t_max);
    double u_obstacles(double s, double l, double t) const;

   private:
    const PotentialField& field_;
    ReachBins bins_;  ///< of the moving obstacles
  };
  /// True when the ego centre at l keeps its footprint inside the band: U_b < inf.
  bool in_band(double l) const { return l > l_lb_ + half_width_ && l < l_ub_ - half_width_; }
  /// How far l lies outside the band (0 inside it) [m].
  double band_excess(double l) const {
    return std::max({0.0, l_lb_ + half_width_ - l, l - (l_ub_ - half_width_)});
  }

  const std::vector<PredictedObstacle>& obstacles() const { return obstacles_; }
  /// The lane boundaries U_b measures to (apf.boundary lanes), right to left; empty otherwise.
  const std::vector<double>& lane_edges() const { return lane_edges_; }
  const ApfParams& params() const { return params_; }
  double l_lb() const { return l_lb_; }
  double l_ub() const { return l_ub_; }
  double ego_half_width() const { return half_width_; }

 private:
  struct Source {        // per-obstacle constants of one cycle
    double cos_h, sin_h; // heading of the footprint in the SL plane
    double half_len, half_wid;  // of the footprint grown by half the ego width [m]
    double mass_ratio;   // M_i / M_ref
    double rel_vs, rel_vl, rel_speed;  // v_ego - v_obs in SL [m/s]
    double rel_as, rel_al, rel_accel;  // a_ego - a_obs in SL [m/s^2]
    double reach_s;      // |s - s_obs| beyond this: no field (d0 + footprint)
  };
  /// 1/2 k_rep max(0, k/d - 1/d0)^2 and its derivative in d.
  double distance_term(double k, double d) const;
  double distance_term_slope(double k, double d) const;
  double k_mi(const Source& src, double so, double lo, double s, double l) const;
  /// Distance from (s, l) to the obstacle's grown footprint centred at (so, lo); 0 inside.
  static double grown_distance(const Source& src, double so, double lo, double s, double l);
  /// U_dyn's velocity and acceleration terms for an obstacle centred at (so, lo).
  double risk_terms(const Source& src, double so, double lo, double s, double l) const;
  /// u_dyn over the obstacles i with only[i] (every one when only is null).
  double u_dyn_of(double s, double l, double t, const char* only) const;
  /// Adds moving obstacle i's U_dyn at (s, l) to u, the obstacle centred at (so, lo).
  void add_dynamic(std::size_t i, double so, double lo, double s, double l, double& u) const;
  /// The bins of the obstacles in_obstacle tests, with its reach at extra_max, and of the
  /// moving ones with U_dyn's reach.
  ReachBins obstacle_bins(double t_max, double extra_max) const;
  ReachBins field_bins(double t_max) const;
  /// Adds static obstacle i's U_rep at (s, l) to u (Eq. 7).
  void add_static(std::size_t i, double s, double l, double& u) const;
  /// in_obstacle's filter along s: obstacle i centred at station so can hold a point at s
  /// with that extra.
  bool may_hold(std::size_t i, double so, double s, double extra) const {
    const auto& ob = obstacles_[i];
    return !(std::abs(s - so) > 0.5 * (ob.length + ob.width) + half_width_ + extra);
  }

  ApfParams params_;
  /// The boundaries U_b is measured to for a point at l.
  void boundary_pair(double l, double& lo, double& hi) const;

  double l_lb_, l_ub_, half_width_;
  std::vector<double> lane_edges_;
  FieldEgo ego_;
  std::vector<PredictedObstacle> obstacles_;
  std::vector<Source> sources_;
};

}  // namespace apfplan
