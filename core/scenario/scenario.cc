#include "core/scenario/scenario.h"

namespace apfplan {

std::vector<double> RoadSpec::lane_lines() const {
  std::vector<double> lines;
  for (int k = lanes_right - 1; k >= 0; --k) lines.push_back(-lane_width * (0.5 + k));
  for (int k = 0; k < lanes_left; ++k) lines.push_back(lane_width * (0.5 + k));
  return lines;
}

bool is_vulnerable(ObstacleKind kind) {
  return kind == ObstacleKind::kPedestrian || kind == ObstacleKind::kBicycle;
}

std::string_view to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kVehicle:
      return "vehicle";
    case ObstacleKind::kTruck:
      return "truck";
    case ObstacleKind::kBicycle:
      return "bicycle";
    case ObstacleKind::kPedestrian:
      return "pedestrian";
    case ObstacleKind::kBarrier:
      return "barrier";
  }
  return "unknown";
}

std::string_view to_string(MotionKind motion) {
  switch (motion) {
    case MotionKind::kStatic:
      return "static";
    case MotionKind::kLaneFollow:
      return "lane_follow";
    case MotionKind::kConstantVelocity:
      return "constant_velocity";
    case MotionKind::kWaypoints:
      return "waypoints";
  }
  return "unknown";
}

}  // namespace apfplan
