// The words a cycle's status, reason and sources are written as (ego.csv's status, reason,
// path_source and speed_source columns), and the reason a failed QP gives.
#include "core/planner/planner.h"

namespace apfplan {

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kFallback:
      return "fallback";
    case PlanStatus::kStop:
      return "stop";
    case PlanStatus::kEmergency:
      return "emergency";
  }
  return "?";
}

std::string_view to_string(PlanReason reason) {
  switch (reason) {
    case PlanReason::kEmergency:
      return "emergency";
    case PlanReason::kNoPath:
      return "no_path";
    case PlanReason::kNoSpeedProfile:
      return "no_speed_profile";
    case PlanReason::kContactPredicted:
      return "contact_predicted";
    case PlanReason::kQpInfeasible:
      return "qp_infeasible";
    case PlanReason::kQpIterationCap:
      return "qp_iteration_cap";
    case PlanReason::kQpNumerical:
      return "qp_numerical";
    case PlanReason::kQpInvalidInput:
      return "qp_invalid_input";
    case PlanReason::kGuideFailed:
      return "guide_failed";
    case PlanReason::kRrtUnsolved:
      return "rrt_unsolved";
    case PlanReason::kYieldBoundsRelaxed:
      return "yield_bounds_relaxed";
    case PlanReason::kOvertakeBoundsRelaxed:
      return "overtake_bounds_relaxed";
    case PlanReason::kFollowersDropped:
      return "followers_dropped";
    case PlanReason::kSpeedLimitExceeded:
      return "speed_limit_exceeded";
    case PlanReason::kSamplingRetry:
      return "sampling_retry";
    case PlanReason::kNone:
      return "none";
  }
  return "?";
}

PlanReason qp_reason(QpStatus status) {
  switch (status) {
    case QpStatus::kInfeasible:
      return PlanReason::kQpInfeasible;
    case QpStatus::kMaxIterations:
      return PlanReason::kQpIterationCap;
    case QpStatus::kNumericalError:
      return PlanReason::kQpNumerical;
    case QpStatus::kInvalidInput:
      return PlanReason::kQpInvalidInput;
    case QpStatus::kOptimal:
    case QpStatus::kNotRun:
      break;
  }
  return PlanReason::kNone;
}

std::string_view to_string(PathSource source) {
  switch (source) {
    case PathSource::kQp:
      return "qp";
    case PathSource::kDp:
      return "dp";
    case PathSource::kLast:
      return "last";
    case PathSource::kHold:
      return "hold";
    case PathSource::kNone:
      return "none";
  }
  return "?";
}

std::string_view to_string(SpeedSource source) {
  switch (source) {
    case SpeedSource::kQp:
      return "qp";
    case SpeedSource::kDp:
      return "dp";
    case SpeedSource::kStop:
      return "stop";
  }
  return "?";
}

}  // namespace apfplan
