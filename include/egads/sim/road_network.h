// Lane geometry of a SUMO network, read once and indexed on a uniform grid
// so that "which lanes are near this point" costs a few cell look-ups.
//
//   egads::NetFile file = egads::ReadNetFile("networks/town03/town03.net.xml");
//   egads::RoadNetwork net(file.DrivableLanes());
//   // or, in tests: egads::RoadNetwork net({lane_a, lane_b});
//   if (auto hit = net.NearestLane({x, y}, 10.0)) {
//     double off = hit->lateral_m;              // signed, + = left of lane direction
//   }
//   bool on_road = net.OnRoad({x, y});
//   for (int i : net.LanesInBox(lo, hi)) draw(net.lanes()[i]);
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace egads {

struct Lane {
  std::string id;
  std::string edge_id;        // for internal (junction) lanes, the ":junction..." edge
  std::vector<Eigen::Vector2d> shape_m;  // centre line, >= 2 points, in driving direction
  double width_m = 3.2;
  double speed_limit_mps = 13.9;
  bool internal = false;      // lane inside a junction
};

// Where a point lies relative to one lane's centre line.
struct LaneHit {
  int lane = -1;              // index into RoadNetwork::lanes()
  double lateral_m = 0.0;     // signed distance to the centre line, + = left
  double s_m = 0.0;           // arc length of the projection along the lane
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit tangent at the projection
};

class RoadNetwork {
 public:
  RoadNetwork() = default;
  explicit RoadNetwork(std::vector<Lane> lanes, double cell_size_m = 25.0);

  const std::vector<Lane>& lanes() const { return lanes_; }
  const Lane& lane(int index) const { return lanes_[index]; }
  std::optional<int> LaneIndex(const std::string& lane_id) const;
  Eigen::Vector2d min_corner() const { return min_; }
  Eigen::Vector2d max_corner() const { return max_; }

  // Lanes with a segment whose bounding box, grown by half the lane width,
  // overlaps the axis-aligned box [lo, hi]. Each lane index appears once.
  std::vector<int> LanesInBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;

  // The lane whose centre line is closest to p, among lanes within
  // search_radius_m; nullopt when none is.
  std::optional<LaneHit> NearestLane(const Eigen::Vector2d& p, double search_radius_m = 10.0) const;

  // A lane's centre-line length, and the point at arc length s along it
  // (clamped to the line).
  double LaneLength(int lane_index) const { return cumulative_s_[lane_index].back(); }
  Eigen::Vector2d PointOnLane(int lane_index, double s_m) const;

  // Projection of p onto one given lane.
  LaneHit ProjectOnLane(int lane_index, const Eigen::Vector2d& p) const;

  // True when p lies on the drivable surface of some lane: within half its
  // width (plus margin_m) of its centre line.
  bool OnRoad(const Eigen::Vector2d& p, double margin_m = 0.0) const;

 private:
  struct Segment {
    int lane;
    int index;  // segment from shape_m[index] to shape_m[index + 1]
  };
  std::vector<int> CellsOf(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;

  std::vector<Lane> lanes_;
  std::unordered_map<std::string, int> index_of_;
  std::vector<std::vector<double>> cumulative_s_;
  std::vector<Segment> segments_;
  std::vector<std::vector<int>> cells_;  // cell -> segment indices
  Eigen::Vector2d min_ = Eigen::Vector2d::Zero(), max_ = Eigen::Vector2d::Zero();
  double cell_size_m_ = 25.0;
  int nx_ = 0, ny_ = 0;
};

}  // namespace egads
