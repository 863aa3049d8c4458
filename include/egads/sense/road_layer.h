// The static part of every image: which pixels of the ego's view are road,
// lane marking or off-road. DirectRoadLayer draws the lanes
// RoadNetwork::LanesInBox returns for the view straight into the ego frame
// (measured costs: docs/benchmarks.md):
//
//   egads::ViewFrame view(ego, opts);                  // ego pose -> pixel frame
//   egads::DirectRoadLayer direct(net, markings);
//   direct.Render(view, classes);                       // classes: S x S CV_8UC1
//
// `classes` holds SemanticClass values: kOffRoad, kRoad or kMarking.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "egads/sense/observation.h"
#include "egads/sim/road_network.h"
#include "egads/sim/vehicle_state.h"

namespace egads {

// World (x east, y north, metres) -> OpenCV pixel coordinates (x right,
// y down, pixel centres at integers): px = m * (x, y, 1).
struct PixelAffine {
  double m[2][3] = {{1, 0, 0}, {0, 1, 0}};
  cv::Point2d operator()(const Eigen::Vector2d& p) const {
    return {m[0][0] * p.x() + m[0][1] * p.y() + m[0][2],
            m[1][0] * p.x() + m[1][1] * p.y() + m[1][2]};
  }
  // The same point in the fixed-point form OpenCV drawing takes (shift bits).
  cv::Point Fixed(const Eigen::Vector2d& p, int shift) const {
    cv::Point2d q = (*this)(p);
    const double s = double(1 << shift);
    return {cvRound(q.x * s), cvRound(q.y * s)};
  }
};

// The ego-centred, heading-up view of one frame.
struct ViewFrame {
  ViewFrame(const VehicleState& ego, const ObservationOptions& opts);
  ViewFrame(const Eigen::Vector2d& ego_pos, double yaw_rad, const ObservationOptions& opts);

  Eigen::Vector2d ego_m;                   // world position of the ego centre
  double yaw_rad = 0.0;
  Eigen::Vector2d heading;                 // (cos yaw, sin yaw)
  Eigen::Vector2d center_m;                // world position of the view's centre
  int size_px = 0;                         // S
  double pixels_per_m = 0.0;
  double ego_u = 0.0, ego_v = 0.0;         // continuous image coords of the ego (pixel (c,r) spans [c,c+1))
  PixelAffine to_pixel;                    // world -> OpenCV pixel coords of the S x S image
  Eigen::Vector2d lo_m, hi_m;              // world axis-aligned box around the view
  Eigen::Vector2d corners_m[4];            // world corners of the view
};

// Fills the convex polygon pts[0..n) (OpenCV pixel coords, n <= 8) with
// `value` in a CV_8UC1 image: every pixel whose centre lies inside or on the
// boundary. Clips to the image. Far cheaper per call than cv::fillConvexPoly
// for the small polygons (vehicle boxes, lane segments) drawn every frame.
void FillConvex(cv::Mat& canvas, const cv::Point2d* pts, int n, unsigned char value);

// Lane markings, prepared once per network: for each lane, the world
// segments to draw along its left border (dashed between lanes of one edge
// driving the same way, solid on the left border of an edge's leftmost lane).
struct LaneMarkings {
  explicit LaneMarkings(const RoadNetwork& net, double dash_m = 3.0, double gap_m = 3.0);
  std::vector<std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>> per_lane;
};

// Draws the surfaces (value kRoad) of `lanes`, then their markings (value
// kMarking), into `classes` through `to_pixel`. Segment quads plus a joint
// patch at every bend, so curved lanes have no gaps.
void DrawLanes(const RoadNetwork& net, const LaneMarkings& markings, const std::vector<int>& lanes,
               const PixelAffine& to_pixel, double pixels_per_m, cv::Mat& classes);

class RoadLayer {
 public:
  virtual ~RoadLayer() = default;
  // classes: S x S CV_8UC1, overwritten.
  virtual void Render(const ViewFrame& view, cv::Mat& classes) = 0;
};

class DirectRoadLayer : public RoadLayer {
 public:
  DirectRoadLayer(const RoadNetwork& net, const LaneMarkings& markings)
      : net_(net), markings_(markings) {}
  void Render(const ViewFrame& view, cv::Mat& classes) override;

 private:
  const RoadNetwork& net_;
  const LaneMarkings& markings_;
};

}  // namespace egads
