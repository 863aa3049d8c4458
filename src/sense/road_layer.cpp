#include "egads/sense/road_layer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>

#include "egads/common/error.h"

namespace egads {
namespace {

Eigen::Vector2d LeftNormal(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

// Lane index within its edge from a SUMO lane id ("edge_2" -> 2), or -1.
int LaneIndexFromId(const std::string& id) {
  const std::size_t us = id.rfind('_');
  if (us == std::string::npos || us + 1 >= id.size()) return -1;
  int v = 0;
  for (std::size_t i = us + 1; i < id.size(); ++i) {
    if (id[i] < '0' || id[i] > '9') return -1;
    v = v * 10 + (id[i] - '0');
  }
  return v;
}

}  // namespace

ViewFrame::ViewFrame(const VehicleState& ego, const ObservationOptions& opts)
    : ViewFrame(ego.center_m, ego.yaw_rad, opts) {}

ViewFrame::ViewFrame(const Eigen::Vector2d& ego_pos, double yaw, const ObservationOptions& opts)
    : ego_m(ego_pos), yaw_rad(yaw), size_px(opts.image_size_px), pixels_per_m(opts.pixels_per_m()) {
  const double s = std::sin(yaw), c = std::cos(yaw), k = pixels_per_m;
  ego_u = 0.5 * size_px;
  ego_v = size_px - opts.d_behind_m * k;
  // Ego frame: forward f = d.h, left l = d.n with h = (c, s), n = (-s, c);
  // image: u = ego_u - k l, v = ego_v - k f; OpenCV coords are u - 0.5, v - 0.5.
  const double ex = ego_pos.x(), ey = ego_pos.y();
  to_pixel.m[0][0] = k * s;
  to_pixel.m[0][1] = -k * c;
  to_pixel.m[0][2] = ego_u - 0.5 - k * (s * ex - c * ey);
  to_pixel.m[1][0] = -k * c;
  to_pixel.m[1][1] = -k * s;
  to_pixel.m[1][2] = ego_v - 0.5 + k * (c * ex + s * ey);

  const Eigen::Vector2d h(c, s), n(-s, c);
  heading = h;
  center_m = ego_pos + (0.5 * opts.range_m - opts.d_behind_m) * h;
  const double f_lo = -opts.d_behind_m, f_hi = opts.range_m - opts.d_behind_m;
  const double l_half = 0.5 * opts.range_m;
  corners_m[0] = ego_pos + f_lo * h - l_half * n;
  corners_m[1] = ego_pos + f_lo * h + l_half * n;
  corners_m[2] = ego_pos + f_hi * h + l_half * n;
  corners_m[3] = ego_pos + f_hi * h - l_half * n;
  lo_m = hi_m = corners_m[0];
  for (const auto& p : corners_m) {
    lo_m = lo_m.cwiseMin(p);
    hi_m = hi_m.cwiseMax(p);
  }
}

LaneMarkings::LaneMarkings(const RoadNetwork& net, double dash_m, double gap_m) {
  const auto& lanes = net.lanes();
  per_lane.resize(lanes.size());
  // edge id -> (lane index within the edge -> lane), for non-internal lanes.
  std::map<std::string, std::map<int, int>> edges;
  for (int i = 0; i < int(lanes.size()); ++i) {
    if (lanes[i].internal) continue;
    const int idx = LaneIndexFromId(lanes[i].id);
    if (idx >= 0) edges[lanes[i].edge_id.empty() ? lanes[i].id : lanes[i].edge_id][idx] = i;
  }
  const double period = dash_m + gap_m;
  for (const auto& [edge, by_index] : edges) {
    const int leftmost = by_index.rbegin()->first;
    for (const auto& [idx, lane_i] : by_index) {
      const bool dashed = idx != leftmost && by_index.count(idx + 1);
      if (idx != leftmost && !dashed) continue;  // a gap in the lane numbering: no line
      const Lane& lane = lanes[lane_i];
      auto& out = per_lane[lane_i];
      const double hw = 0.5 * lane.width_m;
      double s = 0.0;  // arc length at the segment start
      for (std::size_t k = 0; k + 1 < lane.shape_m.size(); ++k) {
        const Eigen::Vector2d a = lane.shape_m[k], b = lane.shape_m[k + 1];
        const double len = (b - a).norm();
        if (len < 1e-6) continue;
        const Eigen::Vector2d d = (b - a) / len, off = hw * LeftNormal(d);
        if (!dashed) {
          out.emplace_back(a + off, b + off);
        } else {
          // Dash intervals [j P, j P + dash] intersected with [s, s + len].
          for (double j = std::floor(s / period) * period; j < s + len; j += period) {
            const double t0 = std::max(j, s) - s, t1 = std::min(j + dash_m, s + len) - s;
            if (t1 > t0 + 1e-6) out.emplace_back(a + t0 * d + off, a + t1 * d + off);
          }
        }
        s += len;
      }
    }
  }
}

void FillConvex(cv::Mat& canvas, const cv::Point2d* pts, int n, unsigned char value) {
  EGADS_CHECK(canvas.type() == CV_8UC1 && n >= 3 && n <= 8, "type " << canvas.type() << ", n " << n);
  double ymin = pts[0].y, ymax = pts[0].y;
  for (int i = 1; i < n; ++i) {
    ymin = std::min(ymin, pts[i].y);
    ymax = std::max(ymax, pts[i].y);
  }
  const int r0 = std::max(0, int(std::ceil(ymin))), r1 = std::min(canvas.rows - 1, int(std::floor(ymax)));
  const double w_max = canvas.cols - 1;
  for (int r = r0; r <= r1; ++r) {
    double xl = std::numeric_limits<double>::max(), xr = -xl;
    for (int i = 0; i < n; ++i) {
      const cv::Point2d& p = pts[i];
      const cv::Point2d& q = pts[(i + 1) % n];
      if ((p.y <= r && r <= q.y) || (q.y <= r && r <= p.y)) {
        if (p.y == q.y) {
          xl = std::min({xl, p.x, q.x});
          xr = std::max({xr, p.x, q.x});
        } else {
          const double x = p.x + (r - p.y) * (q.x - p.x) / (q.y - p.y);
          xl = std::min(xl, x);
          xr = std::max(xr, x);
        }
      }
    }
    if (xl > xr) continue;
    xl = std::max(xl, 0.0);
    xr = std::min(xr, w_max);
    const int c0 = int(std::ceil(xl)), c1 = int(std::floor(xr));
    if (c1 >= c0) std::memset(canvas.ptr<unsigned char>(r) + c0, value, std::size_t(c1 - c0 + 1));
  }
}

void DrawLanes(const RoadNetwork& net, const LaneMarkings& markings, const std::vector<int>& lanes,
               const PixelAffine& T, double pixels_per_m, cv::Mat& classes) {
  EGADS_CHECK(classes.type() == CV_8UC1, "road classes must be CV_8UC1, got type " << classes.type());
  const auto road = (unsigned char)SemanticClass::kRoad;
  const auto mark = (unsigned char)SemanticClass::kMarking;
  cv::Point2d pts[4];
  for (int li : lanes) {
    const Lane& lane = net.lane(li);
    const double hw = 0.5 * lane.width_m;
    Eigen::Vector2d prev_n = Eigen::Vector2d::Zero();
    bool have_prev = false;
    for (std::size_t k = 0; k + 1 < lane.shape_m.size(); ++k) {
      const Eigen::Vector2d a = lane.shape_m[k], b = lane.shape_m[k + 1];
      const double len = (b - a).norm();
      if (len < 1e-6) continue;
      const Eigen::Vector2d n = hw * LeftNormal((b - a) / len);
      if (have_prev && (n - prev_n).squaredNorm() > 1e-4 * hw * hw) {
        // Joint patch: the parallelogram a +- prev_n, a +- n covers the wedge
        // the two quads leave open on the outside of the bend.
        pts[0] = T(a + prev_n);
        pts[1] = T(a + n);
        pts[2] = T(a - prev_n);
        pts[3] = T(a - n);
        FillConvex(classes, pts, 4, road);
      }
      pts[0] = T(a + n);
      pts[1] = T(b + n);
      pts[2] = T(b - n);
      pts[3] = T(a - n);
      FillConvex(classes, pts, 4, road);
      prev_n = n;
      have_prev = true;
    }
  }
  // Markings as thin quads: 0.15 m, but never under one pixel so that no
  // row or column of a line is skipped.
  const double half_w_px = 0.5 * std::max(1.0, 0.15 * pixels_per_m);
  for (int li : lanes) {
    for (const auto& [a, b] : markings.per_lane[li]) {
      const cv::Point2d pa = T(a), pb = T(b);
      cv::Point2d d = pb - pa;
      const double len = std::hypot(d.x, d.y);
      if (len < 1e-9) continue;
      const cv::Point2d nrm(-d.y / len * half_w_px, d.x / len * half_w_px);
      pts[0] = pa + nrm;
      pts[1] = pb + nrm;
      pts[2] = pb - nrm;
      pts[3] = pa - nrm;
      FillConvex(classes, pts, 4, mark);
    }
  }
}

void DirectRoadLayer::Render(const ViewFrame& view, cv::Mat& classes) {
  classes.create(view.size_px, view.size_px, CV_8UC1);
  std::memset(classes.data, 0, classes.total());  // create() gives a continuous buffer
  const std::vector<int> lanes = net_.LanesInBox(view.lo_m, view.hi_m);
  DrawLanes(net_, markings_, lanes, view.to_pixel, view.pixels_per_m, classes);
}

}  // namespace egads
