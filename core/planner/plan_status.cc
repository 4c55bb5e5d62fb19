// The words a cycle's status, reason and sources are written as (ego.csv's status, reason,
// path_source and speed_source columns), the reason a failed QP gives, and the rule that gives
// a cycle its reason and status.
#include <algorithm>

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
    case PlanReason::kStopAcrossLine:
      return "stop_across_line";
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

void note_reason_and_status(const PathStageOutput& path, const SpeedStageOutput& speed,
                            bool contact_stop, bool emergency, bool across_line, Guide guide,
                            PlanningResult& out) {
  // The reason: the most severe, PlanReason's order.
  const auto note = [&out](PlanReason r) { out.reason = std::min(out.reason, r); };
  if (emergency) note(PlanReason::kEmergency);
  if (contact_stop) note(PlanReason::kContactPredicted);
  if (out.path_source == PathSource::kNone) note(PlanReason::kNoPath);
  if (across_line && !emergency) note(PlanReason::kStopAcrossLine);
  if (path.have_path && !speed.dp.ok) note(PlanReason::kNoSpeedProfile);
  note(qp_reason(out.path_qp_status));
  note(qp_reason(out.speed_qp_status));
  const bool guided = path.corridor.size() >= 2;
  if (guided && !path.guide.ok) note(PlanReason::kGuideFailed);
  if (guide == Guide::kRrt && guided && path.guide.ok && !path.guide.rrt_solved) {
    note(PlanReason::kRrtUnsolved);
  }
  if (speed.relaxed.yield) note(PlanReason::kYieldBoundsRelaxed);
  if (speed.relaxed.overtake) note(PlanReason::kOvertakeBoundsRelaxed);
  if (speed.followers_dropped) note(PlanReason::kFollowersDropped);
  if (out.speed_source == SpeedSource::kQp && speed.limit_excess > kSpeedLimitTolerance) {
    note(PlanReason::kSpeedLimitExceeded);
  }
  if (path.sampling_retry) note(PlanReason::kSamplingRetry);
  if (emergency) {
    out.status = PlanStatus::kEmergency;
  } else if (out.path_source == PathSource::kNone || out.speed_source == SpeedSource::kStop) {
    out.status = PlanStatus::kStop;
  } else if (out.reason == PlanReason::kNone) {
    out.status = PlanStatus::kOk;
  } else {
    out.status = PlanStatus::kFallback;
  }
}

}  // namespace apfplan
