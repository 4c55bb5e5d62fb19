#include "core/path/guide_line.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/path/band_guide.h"
#include "core/path/rrt.h"

namespace apfplan {

GuideParams guide_params(const Params& p) {
  return GuideParams{p.apf, p.corridor, p.path_qp, p.rrt, p.safety};
}

std::string_view to_string(Guide kind) {
  switch (kind) {
    case Guide::kTraditional:
      return "traditional";
    case Guide::kDp:
      return "dp";
    case Guide::kRrt:
      return "rrt";
    case Guide::kApf:
      return "apf";
  }
  return "?";
}

std::optional<Guide> parse_guide(std::string_view name) {
  for (const Guide kind : kAllGuides) {
    if (to_string(kind) == name) return kind;
  }
  return std::nullopt;
}

double lane_centre_at(const std::vector<double>& lane_edges, double l) {
  for (std::size_t k = 0; k + 1 < lane_edges.size(); ++k) {
    if (l >= lane_edges[k] && l <= lane_edges[k + 1]) return 0.5 * (lane_edges[k] + lane_edges[k + 1]);
  }
  if (lane_edges.size() >= 2) {
    return l < lane_edges.front() ? 0.5 * (lane_edges[0] + lane_edges[1])
                                  : 0.5 * (lane_edges[lane_edges.size() - 2] + lane_edges.back());
  }
  return l;
}

double apf_guide_point(const PotentialField& field, double s, double t, double l_min, double l_max,
                       double k_att, double l_att) {
  if (l_max <= l_min) return 0.5 * (l_min + l_max);
  auto total = [&](double l) {
    return 0.5 * k_att * (l - l_att) * (l - l_att) + field.u_obstacles(s, l, t);
  };
  const double free_min = std::clamp(l_att, l_min, l_max);
  // Coarse scan for the basin, then golden-section refinement inside it.
  constexpr double kScanStep = 0.1;  // [m]
  const int steps = std::max(2, static_cast<int>(std::ceil((l_max - l_min) / kScanStep)));
  double best_l = free_min, best_u = total(free_min);
  for (int k = 0; k <= steps; ++k) {
    const double l = l_min + (l_max - l_min) * k / steps;
    const double u = total(l);
    if (u < best_u) {
      best_u = u;
      best_l = l;
    }
  }
  const double h = (l_max - l_min) / steps;
  double a = std::max(l_min, best_l - h), b = std::min(l_max, best_l + h);
  constexpr double kGolden = 0.6180339887498949;
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
  double f1 = total(x1), f2 = total(x2);
  for (int it = 0; it < 30 && b - a > 1e-4; ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kGolden * (b - a);
      f1 = total(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kGolden * (b - a);
      f2 = total(x2);
    }
  }
  const double refined = 0.5 * (a + b);
  return total(refined) < best_u ? refined : best_l;
}

namespace {

// The lane centre that attracts the apf line at station s: that of the lane the DP path is in,
// or during a lane change that of the lane being changed to. Reading 45: the DP path crosses the
// lane line a fixed distance ahead of the ego in every cycle, so a line drawn to the DP path's
// lane put the change off cycle after cycle (USA_US101-6_1: no lateral progress in 3.5 s).
double attracting_centre(const GuideLineInput& in, double s) {
  if (std::isfinite(in.changing_to)) return in.changing_to;
  return in.lane_edges.empty() ? 0.0 : lane_centre_at(in.lane_edges, in.dp.eval(s));
}

GuideReference constant_weight(std::vector<double> ref, double weight) {
  GuideReference g;
  g.weight.assign(ref.size(), weight);
  g.ref = std::move(ref);
  return g;
}

class TraditionalGuide final : public GuideLine {
 public:
  Guide kind() const override { return Guide::kTraditional; }
  GuideReference build(const GuideLineInput& in) const override {
    // Eq. 18: the corridor midline with the constant weight w9.
    const Corridor& c = in.corridor;
    std::vector<double> ref(c.s.size());
    for (std::size_t i = 0; i < ref.size(); ++i) ref[i] = 0.5 * (c.l_min[i] + c.l_max[i]);
    return constant_weight(std::move(ref), in.params.path_qp.w9);
  }
};

class DpGuide final : public GuideLine {
 public:
  Guide kind() const override { return Guide::kDp; }
  GuideReference build(const GuideLineInput& in) const override {
    std::vector<double> ref(in.corridor.s.size());
    for (std::size_t i = 0; i < ref.size(); ++i) ref[i] = in.dp.eval(in.corridor.s[i]);
    return constant_weight(std::move(ref), in.params.path_qp.w_dp);
  }
};

class RrtGuide final : public GuideLine {
 public:
  Guide kind() const override { return Guide::kRrt; }
  GuideReference build(const GuideLineInput& in) const override {
    const Corridor& c = in.corridor;
    GuideReference g;
    if (c.s.empty()) {
      g.ok = false;
      return g;
    }
    RrtProblem problem;
    problem.start = {in.start.s, in.start.l};
    problem.goal_s = c.s.back();
    problem.s_min = in.start.s;
    problem.s_max = c.s.back() + in.params.rrt.range;
    problem.l_min = in.field.l_lb() + in.field.ego_half_width();
    problem.l_max = in.field.l_ub() - in.field.ego_half_width();
    const PotentialField& field = in.field;
    const TimeMapping time = in.time;
    const double buffer = in.params.corridor.buffer;
    // Every point's time is time.at(s), within [0, t_max].
    const PotentialField::ObstacleWindow window(field, time.t_max, buffer);
    problem.is_free = [&field, &window, time, buffer](double s, double l) {
      return field.in_band(l) && !window.in_obstacle(s, l, time.at(s), buffer);
    };
    problem.params = in.params.rrt;
    problem.seed = in.seed;
    const RrtResult rrt = plan_rrt(problem);
    g.rrt_path = rrt.path;
    g.rrt_solved = rrt.solved;
    // The tree path as l(s): interpolate along the path's running maximum of s (an RRT path
    // may step back in s), then keep it inside the corridor.
    std::vector<Vec2> mono;
    for (const Vec2& p : rrt.path) {
      if (mono.empty() || p.x > mono.back().x + 1e-9) mono.push_back(p);
    }
    g.ref.resize(c.s.size());
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      const double s = c.s[i];
      double l = mono.empty() ? in.start.l : mono.back().y;
      for (std::size_t k = 1; k < mono.size(); ++k) {
        if (s <= mono[k].x) {
          const double f = (s - mono[k - 1].x) / (mono[k].x - mono[k - 1].x);
          l = mono[k - 1].y + std::clamp(f, 0.0, 1.0) * (mono[k].y - mono[k - 1].y);
          break;
        }
      }
      g.ref[i] = std::clamp(l, c.l_min[i], std::max(c.l_min[i], c.l_max[i]));
    }
    g.weight.assign(c.s.size(), in.params.path_qp.w_rrt);
    return g;
  }
};

class ApfGuide final : public GuideLine {
 public:
  Guide kind() const override { return Guide::kApf; }
  GuideReference build(const GuideLineInput& in) const override {
    return in.params.apf.guide == ApfGuideForm::kBand ? build_band(in) : build_field(in);
  }

 private:
  // Issue 14's guide line (reading, PAPER.md "QP path"): beside each obstacle being passed
  // (Corridor::passed_*), the minimum of the band potential (band_guide.h), with w10 =
  // path_qp.w10_wall; elsewhere the centre of the lane the DP path is in at that station
  // (during a lane change the lane being changed to; the nearest lane centre the corridor
  // leaves open where it shuts that one out), with the
  // field-adaptive w10 of Eq. 20. The gap beside an obstacle then comes from the band and the
  // obstacle's equivalent mass, not from where the lane centres lie.
  static GuideReference build_band(const GuideLineInput& in) {
    const Corridor& c = in.corridor;
    const auto& q = in.params.path_qp;
    const GuideParams& params = in.params;
    GuideReference g;
    g.ref.resize(c.s.size());
    g.weight.resize(c.s.size());
    BandPotential potential;
    potential.k_att = params.apf.k_att;
    potential.k_band = params.apf.k_band;
    potential.eta_band = params.apf.eta_band;
    potential.d0 = params.apf.d0;
    potential.band = safe_band(in.ego_speed, params.safety.gap_max, params.safety.band_min_width);
    potential.ego_half_width = in.field.ego_half_width();
    const bool have_passes = c.passed_right.size() == c.s.size() && c.passed_left.size() == c.s.size();
    const PotentialField::FieldWindow window(in.field, in.time.t_max);  // a station's t is in it
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      const double t = in.time.at(c.s[i]);
      double l_att = attracting_centre(in, c.s[i]);
      if (l_att < c.l_min[i] || l_att > c.l_max[i]) l_att = open_lane_centre(in.lane_edges, c, i, l_att);
      if (i == 0) {
        g.ref[i] = in.start.l;
      } else if (have_passes && (c.passed_right[i].obstacle >= 0 || c.passed_left[i].obstacle >= 0)) {
        BandWall right, left;
        const BandWall* r = wall(in.field, c.passed_right[i], +1, right);
        const BandWall* lw = wall(in.field, c.passed_left[i], -1, left);
        g.ref[i] = band_guide_point(potential, r, lw, l_att, c.l_min[i], c.l_max[i]).l;
        // Full weight beside the obstacle and band_lead before and after; over band_ramp
        // beyond, it eases down to the base weight, so the QP is drawn into the band
        // gradually instead of at a step.
        const double distance = std::min(r != nullptr ? c.passed_right[i].distance : 1e300,
                                         lw != nullptr ? c.passed_left[i].distance : 1e300);
        const double beyond = distance - params.apf.band_lead;
        const double ramp = params.apf.band_ramp;
        const double x = beyond <= 0.0 ? 1.0 : ramp > 0.0 ? std::max(0.0, 1.0 - beyond / ramp) : 0.0;
        const double blend = x * x * (3.0 - 2.0 * x);  // smoothstep
        g.weight[i] = q.w10_base + blend * (q.w10_wall - q.w10_base);
        continue;
      } else {
        g.ref[i] = std::clamp(l_att, c.l_min[i], std::max(c.l_min[i], c.l_max[i]));
      }
      const double u = window.u_obstacles(c.s[i], g.ref[i], t);
      g.weight[i] = std::min(q.w10_max, q.w10_base * (1.0 + q.w10_gain * u / q.u_ref));
    }
    return g;
  }

  static const BandWall* wall(const PotentialField& field, const Corridor::Passed& passed,
                              int side, BandWall& out) {
    if (passed.obstacle < 0) return nullptr;
    out = {side, passed.edge, field.k_mi_beside(static_cast<std::size_t>(passed.obstacle))};
    return &out;
  }

  // The lane centre the corridor leaves open at station i nearest to `l` (l itself if none).
  static double open_lane_centre(const std::vector<double>& lane_edges, const Corridor& c,
                                 std::size_t i, double l) {
    double best = l, best_d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < lane_edges.size(); ++k) {
      const double centre = 0.5 * (lane_edges[k] + lane_edges[k + 1]);
      if (centre < c.l_min[i] || centre > c.l_max[i]) continue;
      if (std::abs(centre - l) < best_d) {
        best_d = std::abs(centre - l);
        best = centre;
      }
    }
    return best;
  }

  // The earlier reading (apf.guide = field).
  static GuideReference build_field(const GuideLineInput& in) {
    // Eqs. 19-20 with the reading of PAPER.md: F_APF(s_i) minimises U_att + U_rep + U_dyn in
    // the corridor; w10(s_i) = w10_base (1 + c U(s_i, F_APF) / U_ref), clipped to w10_max.
    const Corridor& c = in.corridor;
    const auto& q = in.params.path_qp;
    GuideReference g;
    g.ref.resize(c.s.size());
    g.weight.resize(c.s.size());
    // The attracting lane centre: of the lane the DP path is in, looked up to the corridor's
    // lane window ahead, so the line heads for a borrowed lane as early as the corridor opens
    // it. Not behind: holding the borrowed lane after the DP path has left it would make the
    // line put off its return cycle after cycle; the corridor keeps the ego clear of the
    // obstacle while it is still beside it.
    std::vector<double> dp_centre(c.s.size(), 0.0), l_att(c.s.size(), 0.0);
    for (std::size_t i = 0; i < c.s.size(); ++i) dp_centre[i] = attracting_centre(in, c.s[i]);
    const double window = in.lane_window;
    for (std::size_t i = 0, hi = 0; i < c.s.size(); ++i) {
      hi = std::max(hi, i);
      while (hi + 1 < c.s.size() && c.s[hi + 1] <= c.s[i] + window) ++hi;
      for (std::size_t j = i; j <= hi; ++j) {
        if (std::abs(dp_centre[j]) > std::abs(l_att[i])) l_att[i] = dp_centre[j];
      }
      // Where the corridor shuts that lane's centre out (beside an obstacle), the nearest lane
      // centre it leaves open attracts instead.
      if (l_att[i] < c.l_min[i] || l_att[i] > c.l_max[i]) {
        l_att[i] = open_lane_centre(in.lane_edges, c, i, l_att[i]);
      }
    }
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      const double t = in.time.at(c.s[i]);
      const double l = i == 0 ? in.start.l
                              : apf_guide_point(in.field, c.s[i], t, c.l_min[i], c.l_max[i],
                                                in.params.apf.k_att, l_att[i]);
      const double u = in.field.u_obstacles(c.s[i], l, t);
      g.ref[i] = l;
      g.weight[i] = std::min(q.w10_max, q.w10_base * (1.0 + q.w10_gain * u / q.u_ref));
    }
    return g;
  }
};

}  // namespace

std::unique_ptr<GuideLine> make_guide_line(Guide kind) {
  switch (kind) {
    case Guide::kTraditional:
      return std::make_unique<TraditionalGuide>();
    case Guide::kDp:
      return std::make_unique<DpGuide>();
    case Guide::kRrt:
      return std::make_unique<RrtGuide>();
    case Guide::kApf:
      return std::make_unique<ApfGuide>();
  }
  return nullptr;
}

}  // namespace apfplan
