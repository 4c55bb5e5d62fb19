#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/field/potential_field.h"

namespace apfplan {

/// The paper's conventional sampling (uniform) or its APF-based adaptive sampling.
enum class SamplingMode { kUniform, kAdaptive };
std::string_view to_string(SamplingMode mode);

/// When the ego centre reaches station s if it keeps its current speed: where a path stage
/// places the moving obstacles. Speeds below min_speed count as min_speed, and times are capped
/// at t_max (the prediction horizon), so a stopped ego still sees obstacles where they will be.
struct TimeMapping {
  double s0 = 0.0;
  double speed = 0.0;
  double t_max = 8.0;
  double min_speed = 1.0;  ///< [m/s] planner.time_speed_min (the planner sets it)
  double at(double s) const;
};

enum class SampleState : std::uint8_t {
  kKept,
  kOutsideBand,    ///< the ego footprint would leave the drivable band (U_b = inf)
  kInObstacle,     ///< inside an obstacle footprint grown by half the ego width
  kHighPotential,  ///< adaptive only: U_APF > sampling.u_max
  kInsideMargin,   ///< adaptive only: closer to an obstacle than Eq. 4's margin e(v)
};
std::string_view to_string(SampleState state);

struct SlSample {
  double s = 0.0, l = 0.0;
  double t = 0.0;  ///< when the ego would be there (TimeMapping)
  double u = 0.0;  ///< U_APF (+inf outside the band or in an obstacle)
  SampleState state = SampleState::kKept;
};

struct SlGridSpec {
  double s0 = 0.0;       ///< start station; the grid's first column is s0 + ds
  double horizon = 80.0; ///< [m]
  double ds = 8.0;       ///< station spacing [m]
  double dl = 0.25;      ///< lateral spacing [m]; the laterals are k dl, so l = 0 is one
  double u_max = 4.0;    ///< adaptive threshold
  /// Adaptive only: points whose footprint comes closer than this to an obstacle (Eq. 4's
  /// margin e(v) at the ego's speed) are dropped, so the DP borrows the next lane where the
  /// ego's own cannot hold the safe band [m]; 0: none.
  double margin = 0.0;
  SamplingMode mode = SamplingMode::kAdaptive;
  TimeMapping time;
};

/// The SL sampling grid (Section 3.1): stations every ds over the horizon, lateral samples
/// every dl across the drivable band, each scored by the field and kept or dropped.
class SamplingGrid {
 public:
  static SamplingGrid build(const PotentialField& field, const SlGridSpec& spec);

  int num_stations() const { return static_cast<int>(stations_.size()); }
  int num_laterals() const { return static_cast<int>(laterals_.size()); }
  const std::vector<double>& stations() const { return stations_; }
  const std::vector<double>& laterals() const { return laterals_; }
  const SlSample& at(int station, int lateral) const {
    return samples_[static_cast<std::size_t>(station * num_laterals() + lateral)];
  }
  const std::vector<SlSample>& samples() const { return samples_; }
  /// Lateral indices kept at a station, in increasing l.
  const std::vector<int>& kept(int station) const {
    return kept_[static_cast<std::size_t>(station)];
  }
  int total_count() const { return static_cast<int>(samples_.size()); }
  int kept_count() const { return kept_count_; }
  const SlGridSpec& spec() const { return spec_; }

 private:
  SlGridSpec spec_;
  std::vector<double> stations_, laterals_;
  std::vector<SlSample> samples_;
  std::vector<std::vector<int>> kept_;
  int kept_count_ = 0;
};

}  // namespace apfplan
