#include "egads/sim/road_network.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "egads/common/error.h"

namespace egads {
namespace {

// Projection of p on segment [a, b]: (distance along the segment, signed
// lateral offset, + = left of a->b).
struct SegmentProjection {
  double t_m;
  double lateral_m;
  double distance_m;
  Eigen::Vector2d direction;
};

SegmentProjection ProjectOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   const Eigen::Vector2d& p) {
  Eigen::Vector2d ab = b - a;
  double len = ab.norm();
  Eigen::Vector2d dir = len > 1e-9 ? Eigen::Vector2d(ab / len) : Eigen::Vector2d::UnitX();
  Eigen::Vector2d ap = p - a;
  double t = std::clamp(ap.dot(dir), 0.0, len);
  Eigen::Vector2d closest = a + t * dir;
  double cross = dir.x() * ap.y() - dir.y() * ap.x();
  double dist = (p - closest).norm();
  return {t, cross >= 0 ? dist : -dist, dist, dir};
}

}  // namespace

RoadNetwork::RoadNetwork(std::vector<Lane> lanes, double cell_size_m)
    : lanes_(std::move(lanes)), cell_size_m_(cell_size_m) {
  EGADS_CHECK(cell_size_m_ > 0, "cell size must be positive, got " << cell_size_m_);
  if (lanes_.empty()) return;
  min_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
  max_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::lowest());
  cumulative_s_.resize(lanes_.size());
  for (size_t i = 0; i < lanes_.size(); ++i) {
    const Lane& lane = lanes_[i];
    index_of_[lane.id] = static_cast<int>(i);
    EGADS_CHECK(lane.shape_m.size() >= 2, "lane " << lane.id << " has fewer than 2 shape points");
    auto& s = cumulative_s_[i];
    s.resize(lane.shape_m.size(), 0.0);
    for (size_t k = 0; k < lane.shape_m.size(); ++k) {
      min_ = min_.cwiseMin(lane.shape_m[k]);
      max_ = max_.cwiseMax(lane.shape_m[k]);
      if (k > 0) s[k] = s[k - 1] + (lane.shape_m[k] - lane.shape_m[k - 1]).norm();
    }
  }
  // Margin so that lane edges and points just off the road still fall in the grid.
  min_ -= Eigen::Vector2d::Constant(10.0);
  max_ += Eigen::Vector2d::Constant(10.0);
  nx_ = std::max(1, static_cast<int>(std::ceil((max_.x() - min_.x()) / cell_size_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((max_.y() - min_.y()) / cell_size_m_)));
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (size_t i = 0; i < lanes_.size(); ++i) {
    const Lane& lane = lanes_[i];
    double half_width = 0.5 * lane.width_m;
    for (size_t k = 0; k + 1 < lane.shape_m.size(); ++k) {
      Eigen::Vector2d lo = lane.shape_m[k].cwiseMin(lane.shape_m[k + 1]) -
                           Eigen::Vector2d::Constant(half_width);
      Eigen::Vector2d hi = lane.shape_m[k].cwiseMax(lane.shape_m[k + 1]) +
                           Eigen::Vector2d::Constant(half_width);
      int seg = static_cast<int>(segments_.size());
      segments_.push_back({static_cast<int>(i), static_cast<int>(k)});
      for (int c : CellsOf(lo, hi)) cells_[c].push_back(seg);
    }
  }
}

std::vector<int> RoadNetwork::CellsOf(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  std::vector<int> out;
  if (nx_ == 0) return out;
  auto clamp_x = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - min_.x()) / cell_size_m_)), 0, nx_ - 1);
  };
  auto clamp_y = [&](double y) {
    return std::clamp(static_cast<int>(std::floor((y - min_.y()) / cell_size_m_)), 0, ny_ - 1);
  };
  if (hi.x() < min_.x() || hi.y() < min_.y() || lo.x() > max_.x() || lo.y() > max_.y()) return out;
  int x0 = clamp_x(lo.x()), x1 = clamp_x(hi.x());
  int y0 = clamp_y(lo.y()), y1 = clamp_y(hi.y());
  out.reserve(static_cast<size_t>(x1 - x0 + 1) * (y1 - y0 + 1));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) out.push_back(y * nx_ + x);
  return out;
}

std::optional<int> RoadNetwork::LaneIndex(const std::string& lane_id) const {
  auto it = index_of_.find(lane_id);
  if (it == index_of_.end()) return std::nullopt;
  return it->second;
}

std::vector<int> RoadNetwork::LanesInBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  std::vector<int> out;
  std::vector<char> seen(lanes_.size(), 0);
  for (int c : CellsOf(lo, hi)) {
    for (int seg : cells_[c]) {
      int lane = segments_[seg].lane;
      if (seen[lane]) continue;
      const Lane& l = lanes_[lane];
      int k = segments_[seg].index;
      double hw = 0.5 * l.width_m;
      Eigen::Vector2d slo = l.shape_m[k].cwiseMin(l.shape_m[k + 1]) - Eigen::Vector2d::Constant(hw);
      Eigen::Vector2d shi = l.shape_m[k].cwiseMax(l.shape_m[k + 1]) + Eigen::Vector2d::Constant(hw);
      if (shi.x() < lo.x() || shi.y() < lo.y() || slo.x() > hi.x() || slo.y() > hi.y()) continue;
      seen[lane] = 1;
      out.push_back(lane);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

LaneHit RoadNetwork::ProjectOnLane(int lane_index, const Eigen::Vector2d& p) const {
  EGADS_CHECK(lane_index >= 0 && lane_index < static_cast<int>(lanes_.size()),
              "lane index " << lane_index << " out of range");
  const Lane& lane = lanes_[lane_index];
  LaneHit best;
  double best_dist = std::numeric_limits<double>::max();
  for (size_t k = 0; k + 1 < lane.shape_m.size(); ++k) {
    SegmentProjection sp = ProjectOnSegment(lane.shape_m[k], lane.shape_m[k + 1], p);
    if (sp.distance_m < best_dist) {
      best_dist = sp.distance_m;
      best = {lane_index, sp.lateral_m, cumulative_s_[lane_index][k] + sp.t_m, sp.direction};
    }
  }
  return best;
}

Eigen::Vector2d RoadNetwork::PointOnLane(int lane_index, double s_m) const {
  EGADS_CHECK(lane_index >= 0 && lane_index < static_cast<int>(lanes_.size()),
              "lane index " << lane_index << " out of range");
  const std::vector<Eigen::Vector2d>& pts = lanes_[lane_index].shape_m;
  const std::vector<double>& cum = cumulative_s_[lane_index];
  const double s = std::clamp(s_m, 0.0, cum.back());
  // The segment [k, k + 1] that holds s: the first shape point past it, less one.
  const size_t k = std::min<size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin(), pts.size() - 1) - 1;
  const double len = cum[k + 1] - cum[k];
  return len > 0.0 ? Eigen::Vector2d(pts[k] + (s - cum[k]) / len * (pts[k + 1] - pts[k])) : pts[k];
}

std::optional<LaneHit> RoadNetwork::NearestLane(const Eigen::Vector2d& p, double search_radius_m) const {
  std::optional<LaneHit> best;
  double best_dist = search_radius_m;
  Eigen::Vector2d r = Eigen::Vector2d::Constant(search_radius_m);
  for (int c : CellsOf(p - r, p + r)) {
    for (int seg : cells_[c]) {
      const Segment& s = segments_[seg];
      const Lane& lane = lanes_[s.lane];
      SegmentProjection sp = ProjectOnSegment(lane.shape_m[s.index], lane.shape_m[s.index + 1], p);
      // Prefer normal lanes over junction-internal ones at equal distance, so
      // that a point on an edge reports that edge's lane.
      double score = sp.distance_m + (lane.internal ? 1e-3 : 0.0);
      if (score < best_dist) {
        best_dist = score;
        best = LaneHit{s.lane, sp.lateral_m, cumulative_s_[s.lane][s.index] + sp.t_m, sp.direction};
      }
    }
  }
  return best;
}

bool RoadNetwork::OnRoad(const Eigen::Vector2d& p, double margin_m) const {
  Eigen::Vector2d r = Eigen::Vector2d::Constant(0.1);
  for (int c : CellsOf(p - r, p + r)) {
    for (int seg : cells_[c]) {
      const Segment& s = segments_[seg];
      const Lane& lane = lanes_[s.lane];
      SegmentProjection sp = ProjectOnSegment(lane.shape_m[s.index], lane.shape_m[s.index + 1], p);
      if (sp.distance_m <= 0.5 * lane.width_m + margin_m) return true;
    }
  }
  return false;
}

}  // namespace egads
