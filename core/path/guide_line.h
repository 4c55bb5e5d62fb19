#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/field/potential_field.h"
#include "core/geometry/box.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/params/params.h"

namespace apfplan {

/// The four guide lines the paper compares through the same path QP (Section 4).
enum class Guide { kTraditional, kDp, kRrt, kApf };
std::string_view to_string(Guide kind);
std::optional<Guide> parse_guide(std::string_view name);
inline constexpr Guide kAllGuides[] = {Guide::kTraditional, Guide::kDp, Guide::kRrt, Guide::kApf};

/// The parameter groups the guide lines read.
struct GuideParams {
  ApfParams apf;
  CorridorParams corridor;
  PathQpParams path_qp;
  RrtParams rrt;
  SafetyParams safety;
};
GuideParams guide_params(const Params& p);

/// What a guide line may look at: the corridor (whose stations it follows), the DP path, the
/// field, and the start.
struct GuideLineInput {
  const Corridor& corridor;
  const DpPath& dp;
  const PotentialField& field;
  PathStart start;
  TimeMapping time;
  const GuideParams& params;
  std::uint64_t seed = 0;  ///< for rrt: the scenario seed mixed with the cycle index
  /// Lane boundaries from the right road edge to the left one, increasing (for apf: the lane
  /// whose centre attracts the line).
  std::vector<double> lane_edges;
  double lane_window = 4.8;  ///< [m] as CorridorSpec::lane_window
  double ego_speed = 0.0;    ///< [m/s] at the start: Eq. 4's margin of the APF band
  /// During a lane change, the centre of the lane being changed to (NaN otherwise) [m]: for
  /// apf, the lane whose centre attracts the line, instead of the DP path's.
  double changing_to = std::numeric_limits<double>::quiet_NaN();
};

/// The guide-line term of the path QP: sum_i weight[i] (l_i - ref[i])^2 at the corridor's
/// stations (Eqs. 18-20).
struct GuideReference {
  std::vector<double> ref;
  std::vector<double> weight;
  bool ok = true;                ///< false when the guide line could not be built
  std::vector<Vec2> rrt_path;    ///< rrt only: the raw tree path (s, l), for figures
  bool rrt_solved = false;
};

/// One interface, four kinds (selected by name).
class GuideLine {
 public:
  virtual ~GuideLine() = default;
  virtual Guide kind() const = 0;
  virtual GuideReference build(const GuideLineInput& input) const = 0;
};

std::unique_ptr<GuideLine> make_guide_line(Guide kind);

/// The APF guide line at one station (reading, PAPER.md "QP path"): the l in [l_min, l_max]
/// minimising U_att(l) + U_rep(s, l) + U_dyn(s, l, t) with U_att = k_att (l - l_att)^2 / 2,
/// l_att the centre of the lane the DP path is in up to the corridor's lane window ahead of s (the ego lane,
/// l_att = 0, unless the DP path borrows the next lane). Attraction to the ego-lane centre alone would pull the line
/// back to l = 0 all along a lane borrow except right beside the obstacle, and the QP would
/// cut the corner (measured: gaps of 0.45-0.7 m on paper_static). U_b is left out: at eta = 5
/// its slope at the centre of a 3.5 m lane at the road edge is 0.9 /m, which would hold the
/// free-road line 0.5 m off the centre; the corridor keeps the line in the band instead.
double apf_guide_point(const PotentialField& field, double s, double t, double l_min, double l_max,
                       double k_att, double l_att);

/// The centre of the lane holding l (lane_edges increasing); l itself when off the road.
double lane_centre_at(const std::vector<double>& lane_edges, double l);

}  // namespace apfplan
