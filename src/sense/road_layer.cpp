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

TiledRoadLayer::TiledRoadLayer(const RoadNetwork& net, const LaneMarkings& markings,
                               double pixels_per_m, int tile_px, double cache_mb)
    : net_(net), markings_(markings), ppm_(pixels_per_m), tile_px_(tile_px) {
  const std::size_t tile_bytes = std::size_t(tile_px) * tile_px;
  // Never fewer tiles than one view can touch (3 x 3), so a frame never
  // evicts the tiles it is composing.
  budget_bytes_ = std::max<std::size_t>(std::size_t(cache_mb * 1024.0 * 1024.0), 9 * tile_bytes);
  origin_m_ = {net.min_corner().x(), net.max_corner().y()};
}

const TiledRoadLayer::Tile& TiledRoadLayer::GetTile(int tx, int ty) {
  ++clock_;
  auto it = tiles_.find(Key(tx, ty));
  if (it != tiles_.end()) {
    it->second.last_used = clock_;
    return it->second;
  }
  const double side_m = tile_px_ / ppm_;
  const Eigen::Vector2d lo(origin_m_.x() + tx * side_m, origin_m_.y() - (ty + 1) * side_m);
  const Eigen::Vector2d hi(lo.x() + side_m, lo.y() + side_m);
  Tile tile;
  tile.last_used = clock_;
  const std::vector<int> lanes = net_.LanesInBox(lo, hi);
  if (!lanes.empty()) {
    const std::size_t bytes = std::size_t(tile_px_) * tile_px_;
    while (resident_bytes_ + bytes > budget_bytes_) {
      auto victim = tiles_.end();
      for (auto jt = tiles_.begin(); jt != tiles_.end(); ++jt) {
        if (!jt->second.pixels.empty() &&
            (victim == tiles_.end() || jt->second.last_used < victim->second.last_used)) {
          victim = jt;
        }
      }
      if (victim == tiles_.end()) break;
      resident_bytes_ -= victim->second.pixels.total();
      tiles_.erase(victim);
      ++evicted_;
    }
    tile.pixels = cv::Mat::zeros(tile_px_, tile_px_, CV_8UC1);
    // World -> OpenCV coords inside this tile (north up).
    PixelAffine T;
    T.m[0][0] = ppm_;
    T.m[0][1] = 0.0;
    T.m[0][2] = -origin_m_.x() * ppm_ - 0.5 - double(tx) * tile_px_;
    T.m[1][0] = 0.0;
    T.m[1][1] = -ppm_;
    T.m[1][2] = origin_m_.y() * ppm_ - 0.5 - double(ty) * tile_px_;
    DrawLanes(net_, markings_, lanes, T, ppm_, tile.pixels);
    resident_bytes_ += bytes;
    ++created_;
  }
  return tiles_.emplace(Key(tx, ty), std::move(tile)).first->second;
}

void TiledRoadLayer::Render(const ViewFrame& view, cv::Mat& classes) {
  const int S = view.size_px;
  classes.create(S, S, CV_8UC1);
  // Global pixel grid: continuous gx = (x - ox) ppm, gy = (oy - y) ppm.
  double gx_min = std::numeric_limits<double>::max(), gy_min = gx_min;
  double gx_max = -gx_min, gy_max = -gx_min;
  for (const auto& p : view.corners_m) {
    const double gx = (p.x() - origin_m_.x()) * ppm_, gy = (origin_m_.y() - p.y()) * ppm_;
    gx_min = std::min(gx_min, gx);
    gx_max = std::max(gx_max, gx);
    gy_min = std::min(gy_min, gy);
    gy_max = std::max(gy_max, gy);
  }
  const int gx_lo = int(std::floor(gx_min)) - 1, gx_hi = int(std::ceil(gx_max)) + 1;
  const int gy_lo = int(std::floor(gy_min)) - 1, gy_hi = int(std::ceil(gy_max)) + 1;
  const int w = gx_hi - gx_lo, h = gy_hi - gy_lo;
  if (mosaic_.rows < h || mosaic_.cols < w) {
    const int side = std::max({h, w, int(std::ceil(S * std::sqrt(2.0))) + 4});
    mosaic_.create(side, side, CV_8UC1);
  }
  cv::Mat mosaic = mosaic_(cv::Rect(0, 0, w, h));

  auto floor_div = [](int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  const int tx0 = floor_div(gx_lo, tile_px_), tx1 = floor_div(gx_hi - 1, tile_px_);
  const int ty0 = floor_div(gy_lo, tile_px_), ty1 = floor_div(gy_hi - 1, tile_px_);
  const double side_m = tile_px_ / ppm_;
  const Eigen::Vector2d net_lo = net_.min_corner(), net_hi = net_.max_corner();
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      // Overlap of this tile with the mosaic, in global pixels.
      const int x0 = std::max(gx_lo, tx * tile_px_), x1 = std::min(gx_hi, (tx + 1) * tile_px_);
      const int y0 = std::max(gy_lo, ty * tile_px_), y1 = std::min(gy_hi, (ty + 1) * tile_px_);
      const cv::Rect dst(x0 - gx_lo, y0 - gy_lo, x1 - x0, y1 - y0);
      // Tiles entirely outside the network are off-road; they are not stored.
      const double wx0 = origin_m_.x() + tx * side_m, wy1 = origin_m_.y() - ty * side_m;
      const bool outside = wx0 > net_hi.x() + 10.0 || wx0 + side_m < net_lo.x() - 10.0 ||
                           wy1 < net_lo.y() - 10.0 || wy1 - side_m > net_hi.y() + 10.0;
      const Tile* tile = outside ? nullptr : &GetTile(tx, ty);
      if (tile == nullptr || tile->pixels.empty()) {
        mosaic(dst).setTo(cv::Scalar(0));
      } else {
        tile->pixels(cv::Rect(x0 - tx * tile_px_, y0 - ty * tile_px_, x1 - x0, y1 - y0))
            .copyTo(mosaic(dst));
      }
    }
  }

  // dst OpenCV coords (col, row) -> mosaic OpenCV coords; see ViewFrame for the frame.
  const double s = std::sin(view.yaw_rad), c = std::cos(view.yaw_rad);
  const double ex = view.ego_m.x(), ey = view.ego_m.y();
  const double gx0 = (ex - origin_m_.x()) * ppm_ + c * (view.ego_v - 0.5) - s * (view.ego_u - 0.5);
  const double gy0 = (origin_m_.y() - ey) * ppm_ - s * (view.ego_v - 0.5) - c * (view.ego_u - 0.5);
  const cv::Matx23d M(s, -c, gx0 - 0.5 - gx_lo, c, s, gy0 - 0.5 - gy_lo);
  cv::warpAffine(mosaic, classes, M, cv::Size(S, S), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
}

TileStats TiledRoadLayer::stats() const {
  TileStats st;
  for (const auto& [key, tile] : tiles_) {
    if (tile.pixels.empty()) {
      ++st.empty_tiles;
    } else {
      ++st.resident_tiles;
    }
  }
  st.resident_bytes = resident_bytes_;
  st.created = created_;
  st.evicted = evicted_;
  st.budget_bytes = budget_bytes_;
  st.tile_side_m = tile_px_ / ppm_;
  return st;
}

}  // namespace egads
