// The XY figure of a CommonRoad run on synthetic data: it renders, shades the route's
// lanelets and draws the recorded obstacles where they are.
#include <gtest/gtest.h>

#include "core/render/commonroad_figure.h"

namespace apfplan::render {
namespace {

TEST(CommonRoadFigure, ShadesTheRouteAndDrawsTheTraffic) {
  Scenario sc;
  sc.ego.length = 4.5;
  sc.ego.width = 1.8;
  CommonRoadSource src;
  src.benchmark_id = "ZAM_Test-1_1_T-1";
  src.version = "2020a";
  src.planning_problem = "1";
  src.lanelets = {{"1", {{0, 1.75}, {100, 1.75}}, {{0, -1.75}, {100, -1.75}}, true},
                  {"2", {{0, 5.25}, {100, 5.25}}, {{0, 1.75}, {100, 1.75}}, false}};
  sc.commonroad = src;
  GoalSpec goal;
  goal.t_from = 2.0;
  goal.t_to = 3.0;
  goal.areas = {{"lanelet 1", {{60, -1.75}, {100, -1.75}, {100, 1.75}, {60, 1.75}}, 0, 0, 0}};
  sc.goal = goal;
  RunSeries run;
  run.folder = run.guide = "apf";
  ObstacleTrack car;
  car.id = "7";
  car.kind = "vehicle";
  for (int i = 0; i <= 30; ++i) {
    const double t = 0.1 * i;
    run.ego.t.push_back(t);
    run.ego.x.push_back(10.0 + 10.0 * t);
    run.ego.y.push_back(0.0);
    run.ego.heading_rad.push_back(0.0);
    car.t.push_back(t);
    car.x.push_back(30.0 + 8.0 * t);
    car.y.push_back(3.5);
    car.heading_rad.push_back(0.0);
    car.length_m.push_back(4.5);
    car.width_m.push_back(2.0);
  }
  run.obstacles = {car};
  const Figure fig = commonroad_xy_figure("ZAM_Test-1_1_T-1", sc, {run}, RenderOptions{800, 450, 0.5});
  ASSERT_TRUE(fig.status().ok()) << fig.status().error().message;
  const cv::Mat image = fig.render();
  ASSERT_EQ(image.cols, 800);
  // The route's shade (sky blue over white) and the obstacle grey are both there.
  int route = 0, grey = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);  // BGR
      if (p[0] > 220 && p[1] > 220 && p[2] < 215 && p[2] > 170) ++route;
      if (p[0] == p[1] && p[1] == p[2] && p[0] > 60 && p[0] < 160) ++grey;
    }
  }
  EXPECT_GT(route, 500);
  EXPECT_GT(grey, 100);
}

}  // namespace
}  // namespace apfplan::render
