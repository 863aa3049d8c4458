#include "egads/sense/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "egads/common/error.h"
#include "egads/sim/route_planner.h"

namespace egads {
namespace {

constexpr int kShift = 4;  // fixed-point bits for OpenCV drawing
constexpr int kBirdeye = 0, kLidar = 1, kLidarNoGround = 2, kSemantic = 3;

struct Rgb {
  unsigned char r, g, b;
};
// Birdeye colours.
constexpr Rgb kBevOffRoad{0, 0, 0}, kBevRoad{96, 96, 96}, kBevMarking{224, 224, 224};
constexpr Rgb kBevRoute{0, 0, 255}, kBevVehicle{0, 255, 0}, kBevEgo{255, 0, 0};
// Stop bars of red and yellow lights (birdeye and semantic), and their
// palette indices (above every vehicle-history index).
constexpr Rgb kSignalRed{255, 0, 255}, kSignalYellow{255, 255, 0};
constexpr int kSignalRedIndex = 250, kSignalYellowIndex = 251;
constexpr double kSignalDepthM = 1.5;  // along the lane, ending at the stop line
// Semantic colours, by SemanticClass.
constexpr Rgb kSemColor[6] = {{0, 0, 0},      {128, 64, 128}, {157, 234, 50},
                              {0, 160, 255},  {0, 0, 142},    {220, 20, 60}};

std::uint32_t Pack(Rgb c) { return std::uint32_t(c.r) | std::uint32_t(c.g) << 8 | std::uint32_t(c.b) << 16; }

// Colour of something drawn `age` frames ago out of `history`: fades from
// `c` towards the road colour.
Rgb Faded(Rgb c, int age, int history) {
  const double a = double(age) / history;
  auto mix = [a](unsigned char x, unsigned char road) {
    return (unsigned char)std::lround((1 - a) * x + a * road);
  };
  return {mix(c.r, kBevRoad.r), mix(c.g, kBevRoad.g), mix(c.b, kBevRoad.b)};
}

int VehicleIndex(int age) { return age == 0 ? int(SemanticClass::kVehicle) : 6 + 2 * (age - 1); }
int EgoIndex(int age) { return age == 0 ? int(SemanticClass::kEgo) : 7 + 2 * (age - 1); }

int BaseIndexOf(const std::string& name) {
  const auto& b = BaseObservationTypes();
  return int(std::find(b.begin(), b.end(), name) - b.begin());
}

// rgb (CV_8UC3) = palette[index] per pixel; palette entries 0x00BBGGRR.
void PaletteFill(const cv::Mat& index, const std::uint32_t* palette, cv::Mat& rgb) {
  const int n = index.rows * index.cols;
  const unsigned char* src = index.ptr<unsigned char>();
  unsigned char* dst = rgb.ptr<unsigned char>();
  // 4-byte stores overlapping the next pixel; the last pixel byte by byte.
  for (int i = 0; i + 1 < n; ++i) std::memcpy(dst + 3 * i, &palette[src[i]], 4);
  const std::uint32_t last = palette[src[n - 1]];
  dst[3 * (n - 1)] = last & 0xff;
  dst[3 * (n - 1) + 1] = (last >> 8) & 0xff;
  dst[3 * (n - 1) + 2] = (last >> 16) & 0xff;
}

// dst[p * C + k] = src[k][3 * p]: stacks channels of 3-channel images.
template <int C>
void InterleaveFixed(const unsigned char* const* src_in, int n, unsigned char* dst) {
  const unsigned char* src[C];
  for (int k = 0; k < C; ++k) src[k] = src_in[k];
  for (int p = 0; p < n; ++p, dst += C) {
    for (int k = 0; k < C; ++k) dst[k] = src[k][3 * p];
  }
}

void Interleave(const unsigned char* const* src, int C, int n, unsigned char* dst) {
  switch (C) {
    case 1: return InterleaveFixed<1>(src, n, dst);
    case 2: return InterleaveFixed<2>(src, n, dst);
    case 3: return InterleaveFixed<3>(src, n, dst);
    case 4: return InterleaveFixed<4>(src, n, dst);
    case 5: return InterleaveFixed<5>(src, n, dst);
    case 6: return InterleaveFixed<6>(src, n, dst);
    case 7: return InterleaveFixed<7>(src, n, dst);
    case 8: return InterleaveFixed<8>(src, n, dst);
    case 9: return InterleaveFixed<9>(src, n, dst);
    case 12: return InterleaveFixed<12>(src, n, dst);
    default:
      for (int p = 0; p < n; ++p, dst += C) {
        for (int k = 0; k < C; ++k) dst[k] = src[k][3 * p];
      }
  }
}

}  // namespace

int SpeedGaugeWidthPx(int image_size_px) { return std::max(2, image_size_px / 32); }

namespace {

std::string FileName(const std::string& name) {
  std::string s = name;
  for (char& ch : s) {
    if (ch == ':' || ch == '+' || ch == '.' || ch == '/') ch = '_';
  }
  return s;
}

// The speed and out-of-lane gauges (ObservationOptions::speed_gauge_mps,
// out_of_lane_gauge_m): a white bar up the left (speed) or right edge, every
// channel 255, `fraction` (clamped to [0, 1]) of the height.
void DrawUprightBar(cv::Mat& image, double fraction, bool left) {
  const int S = image.rows, width = SpeedGaugeWidthPx(S);
  const int height = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * S));
  if (height > 0) image(cv::Rect(left ? 0 : S - width, S - height, width, height)).setTo(cv::Scalar::all(255));
}

// The steer and route gauges: a white bar along the bottom (steer) or top
// (route) edge from the centre column, to the left for fraction > 0 (a left
// wheel; a route that bears left), `fraction` (clamped to [-1, 1]) of half
// the width.
void DrawCentredBar(cv::Mat& image, double fraction, bool top) {
  const int S = image.rows, height = std::max(2, S / 32);
  const int length = static_cast<int>(std::lround(std::abs(std::clamp(fraction, -1.0, 1.0)) * S / 2));
  if (length == 0) return;
  const int x0 = fraction > 0.0 ? S / 2 - length : S / 2;
  image(cv::Rect(x0, top ? 0 : S - height, length, height)).setTo(cv::Scalar::all(255));
}

// The bearing (radians, + = left of the heading) of the route point ahead_m
// along the route from the ego's projection onto it.
double RouteBearingRad(const std::vector<Eigen::Vector2d>& route, const VehicleState& ego, double ahead_m) {
  const std::vector<float> p = RouteAheadInEgoFrame(route, ego.center_m, ego.yaw_rad, 1, ahead_m);
  return std::atan2(p[1], p[0]);
}

}  // namespace

const cv::Mat* Observation::Find(const std::string& name) const {
  for (const auto& im : images) {
    if (im.name == name) return &im.image;
  }
  return nullptr;
}

const cv::Mat& Observation::Get(const std::string& name) const {
  if (const cv::Mat* m = Find(name)) return *m;
  throw std::out_of_range("observation has no image '" + name + "'");
}

Rasterizer::Rasterizer(const RoadNetwork& net, ObservationOptions options)
    : net_(net), options_(std::move(options)) {
  options_.Validate();
  const int S = options_.image_size_px;
  for (const auto& type : options_.types) {
    Output out;
    out.name = type;
    const int b = BaseIndexOf(type);
    if (b < int(BaseObservationTypes().size())) {
      out.base = b;
      need_[b] = true;
    } else {
      // "fusion:a+b.ch+..." (validated already)
      const std::string spec = type.substr(std::string("fusion:").size());
      std::size_t start = 0;
      while (true) {
        const std::size_t plus = spec.find('+', start);
        const std::string part = spec.substr(start, plus == std::string::npos ? plus : plus - start);
        const std::size_t dot = part.find('.');
        const std::string base = part.substr(0, dot);
        const int src = BaseIndexOf(base);
        need_[src] = true;
        const auto& names = ChannelNames(base);
        if (dot == std::string::npos) {
          for (int ch = 0; ch < int(names.size()); ++ch) out.parts.push_back({src, ch});
        } else {
          const int ch = int(std::find(names.begin(), names.end(), part.substr(dot + 1)) - names.begin());
          out.parts.push_back({src, ch});
        }
        if (plus == std::string::npos) break;
        start = plus + 1;
      }
    }
    outputs_.push_back(std::move(out));
  }
  if (outputs_.empty()) return;  // nothing to render, nothing to prepare

  for (int b = 0; b < 4; ++b) {
    if (need_[b]) base_[b] = cv::Mat::zeros(S, S, CV_8UC3);
  }
  for (const auto& out : outputs_) {
    cv::Mat img = out.base >= 0 ? base_[out.base]
                                : cv::Mat::zeros(S, S, CV_8UC(int(out.parts.size())));
    obs_.images.push_back({out.name, img});
  }
  markings_ = std::make_unique<LaneMarkings>(net_);
  road_ = std::make_unique<DirectRoadLayer>(net_, *markings_);
  classes_ = cv::Mat::zeros(S, S, CV_8UC1);
  canvas_ = cv::Mat::zeros(S, S, CV_8UC1);
  const Rgb bev[6] = {kBevOffRoad, kBevRoad, kBevMarking, kBevRoute, kBevVehicle, kBevEgo};
  for (int i = 0; i < 6; ++i) {
    bev_palette_[i] = Pack(bev[i]);
    sem_palette_[i] = Pack(kSemColor[i]);
  }
  bev_palette_[kSignalRedIndex] = sem_palette_[kSignalRedIndex] = Pack(kSignalRed);
  bev_palette_[kSignalYellowIndex] = sem_palette_[kSignalYellowIndex] = Pack(kSignalYellow);
  for (int age = 1; age < options_.history; ++age) {
    bev_palette_[VehicleIndex(age)] = Pack(Faded(kBevVehicle, age, options_.history));
    bev_palette_[EgoIndex(age)] = Pack(Faded(kBevEgo, age, options_.history));
  }
  frames_.resize(options_.history);
  for (auto& f : frames_) f.others.reserve(64);
  if (need_[kLidar] || need_[kLidarNoGround]) {
    const int n = options_.lidar_rays;
    ray_cos_.resize(n);
    ray_sin_.resize(n);
    hit_m_.resize(n);
    fan_.resize(n);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      ray_cos_[i] = std::cos(a);
      ray_sin_[i] = std::sin(a);
    }
    for (auto& ch : lidar_ch_) ch = cv::Mat::zeros(S, S, CV_8UC1);
    zeros_ = cv::Mat::zeros(S, S, CV_8UC1);
    signal_ch_ = cv::Mat::zeros(S, S, CV_8UC1);
  }
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::Reset() {
  head_ = -1;
  filled_ = 0;
  for (auto& f : frames_) f.others.clear();
}

Rasterizer::Box Rasterizer::MakeBox(const VehicleState& v) {
  Box b;
  b.center = v.center_m;
  b.axis_f = v.Heading();
  b.axis_l = {-b.axis_f.y(), b.axis_f.x()};
  b.half_len = 0.5 * v.length_m;
  b.half_wid = 0.5 * v.width_m;
  return b;
}

bool Rasterizer::BoxInView(const ViewFrame& view, const Box& b) const {
  // Circle test around the view's centre: cheap and conservative.
  const double reach = options_.range_m * M_SQRT1_2 + b.half_len + b.half_wid;
  return (b.center - view.center_m).squaredNorm() <= reach * reach;
}

void Rasterizer::DrawBox(cv::Mat& canvas, const ViewFrame& view, const Box& b, int value) const {
  // At least one pixel across, so that no vehicle falls between pixel centres.
  const double min_half = 0.5 / view.pixels_per_m;
  const Eigen::Vector2d f = std::max(b.half_len, min_half) * b.axis_f;
  const Eigen::Vector2d l = std::max(b.half_wid, min_half) * b.axis_l;
  const cv::Point2d pts[4] = {view.to_pixel(b.center + f + l), view.to_pixel(b.center + f - l),
                              view.to_pixel(b.center - f - l), view.to_pixel(b.center - f + l)};
  FillConvex(canvas, pts, 4, (unsigned char)value);
}

void Rasterizer::DrawRoute(cv::Mat& canvas, const ViewFrame& view,
                           const std::vector<Eigen::Vector2d>& route, int value) const {
  if (route.size() < 2) return;
  const int thickness = std::max(1, int(std::lround(options_.route_width_m * view.pixels_per_m)));
  const double S = view.size_px, pad = thickness + 1;
  // Outcode of a point relative to the (padded) image, for trivial rejection.
  auto code = [&](const cv::Point2d& p) {
    return (p.x < -pad ? 1 : 0) | (p.x > S + pad ? 2 : 0) | (p.y < -pad ? 4 : 0) |
           (p.y > S + pad ? 8 : 0);
  };
  const double scale = 1 << kShift;
  cv::Point run[64];
  int n = 0;
  cv::Point2d prev = view.to_pixel(route[0]);
  int prev_code = code(prev);
  auto flush = [&] {
    if (n >= 2) {
      const cv::Point* p = run;
      cv::polylines(canvas, &p, &n, 1, false, cv::Scalar(value), thickness, cv::LINE_8, kShift);
    }
    n = 0;
  };
  for (std::size_t i = 1; i < route.size(); ++i) {
    const cv::Point2d cur = view.to_pixel(route[i]);
    const int cur_code = code(cur);
    if ((prev_code & cur_code) != 0) {
      flush();
    } else {
      if (n == 0) run[n++] = cv::Point(cvRound(prev.x * scale), cvRound(prev.y * scale));
      run[n++] = cv::Point(cvRound(cur.x * scale), cvRound(cur.y * scale));
      if (n == 64) {
        const cv::Point last = run[63];
        flush();
        run[n++] = last;
      }
    }
    prev = cur;
    prev_code = cur_code;
  }
  flush();
}

const Observation& Rasterizer::Render(const VehicleState& ego, const std::vector<VehicleState>& others,
                                      const std::vector<Eigen::Vector2d>& route,
                                      const std::vector<SignalMark>& signals, const EgoGauges& gauges) {
  if (outputs_.empty()) return obs_;
  const ViewFrame view(ego, options_);

  // Record this step; vehicles far from the view can not enter it within
  // the history, so they are not kept.
  head_ = (head_ + 1) % options_.history;
  filled_ = std::min(filled_ + 1, options_.history);
  Frame& frame = frames_[head_];
  frame.ego = MakeBox(ego);
  frame.others.clear();
  const double keep = options_.range_m * M_SQRT1_2 + options_.range_m + 40.0;
  for (const auto& v : others) {
    if (!ego.id.empty() && v.id == ego.id) continue;  // the ego itself, when listed among all vehicles
    if ((v.center_m - ego.center_m).squaredNorm() <= keep * keep) frame.others.push_back(MakeBox(v));
  }

  road_->Render(view, classes_);
  if (need_[kBirdeye]) RenderBirdeye(view, route, signals);
  if (need_[kSemantic]) RenderSemantic(view, route, signals);
  if (need_[kLidar] || need_[kLidarNoGround]) {
    CastRays(view);
    RenderLidar(view, route, signals, need_[kLidar]);
  }
  if (options_.speed_gauge_mps > 0.0)
    for (int b = 0; b < 4; ++b)
      if (need_[b]) DrawUprightBar(base_[b], ego.speed_mps / options_.speed_gauge_mps, /*left=*/true);
  if (options_.out_of_lane_gauge_m > 0.0)
    for (int b = 0; b < 4; ++b)
      if (need_[b]) DrawUprightBar(base_[b], gauges.out_of_lane_m / options_.out_of_lane_gauge_m, /*left=*/false);
  if (options_.steer_gauge_rad > 0.0)
    for (int b = 0; b < 4; ++b)
      if (need_[b]) DrawCentredBar(base_[b], gauges.steer_rad / options_.steer_gauge_rad, /*top=*/false);
  if (options_.route_gauge_m > 0.0 && route.size() >= 2) {
    const double fraction = RouteBearingRad(route, ego, options_.route_gauge_m) / (M_PI / 4);
    for (int b = 0; b < 4; ++b)
      if (need_[b]) DrawCentredBar(base_[b], fraction, /*top=*/true);
  }

  // Fusions: stack the channels of the base images.
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    const Output& out = outputs_[o];
    if (out.base >= 0) continue;
    // Interleave by hand: cv::mixChannels costs more than the images it mixes.
    const int C = int(out.parts.size()), n = options_.image_size_px * options_.image_size_px;
    std::vector<const unsigned char*>& src = fusion_src_;
    src.resize(C);
    for (int k = 0; k < C; ++k) src[k] = base_[out.parts[k].source].data + out.parts[k].channel;
    Interleave(src.data(), C, n, obs_.images[o].image.data);
  }
  return obs_;
}

void Rasterizer::DrawSignals(cv::Mat& canvas, const ViewFrame& view, const std::vector<SignalMark>& signals,
                             int red_value, int yellow_value) const {
  for (const SignalMark& m : signals) {
    const Eigen::Vector2d across(-m.direction.y(), m.direction.x());
    const Eigen::Vector2d l = 0.5 * m.width_m * across, back = kSignalDepthM * m.direction;
    const cv::Point2d pts[4] = {view.to_pixel(m.stop_m + l), view.to_pixel(m.stop_m - l),
                                view.to_pixel(m.stop_m - l - back), view.to_pixel(m.stop_m + l - back)};
    FillConvex(canvas, pts, 4, (unsigned char)(m.color == SignalColor::kRed ? red_value : yellow_value));
  }
}

void Rasterizer::RenderBirdeye(const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                               const std::vector<SignalMark>& signals) {
  classes_.copyTo(canvas_);
  DrawRoute(canvas_, view, route, int(SemanticClass::kRoute));
  DrawSignals(canvas_, view, signals, kSignalRedIndex, kSignalYellowIndex);
  const int H = options_.history;
  for (int age = filled_ - 1; age >= 0; --age) {
    const Frame& f = frames_[(head_ - age + H) % H];
    for (const Box& b : f.others) {
      if (BoxInView(view, b)) DrawBox(canvas_, view, b, VehicleIndex(age));
    }
    if (BoxInView(view, f.ego)) DrawBox(canvas_, view, f.ego, EgoIndex(age));
  }
  PaletteFill(canvas_, bev_palette_, base_[kBirdeye]);
}

void Rasterizer::RenderSemantic(const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                                const std::vector<SignalMark>& signals) {
  classes_.copyTo(canvas_);
  DrawRoute(canvas_, view, route, int(SemanticClass::kRoute));
  DrawSignals(canvas_, view, signals, kSignalRedIndex, kSignalYellowIndex);
  const Frame& f = frames_[head_];
  for (const Box& b : f.others) {
    if (BoxInView(view, b)) DrawBox(canvas_, view, b, int(SemanticClass::kVehicle));
  }
  DrawBox(canvas_, view, f.ego, int(SemanticClass::kEgo));
  PaletteFill(canvas_, sem_palette_, base_[kSemantic]);
}

void Rasterizer::CastRays(const ViewFrame& view) {
  const int n = options_.lidar_rays;
  const double range = options_.lidar_range_m, dtheta = 2.0 * M_PI / n;
  std::fill(hit_m_.begin(), hit_m_.end(), range);
  const Frame& f = frames_[head_];
  const Eigen::Vector2d h(std::cos(view.yaw_rad), std::sin(view.yaw_rad)), nl(-h.y(), h.x());
  for (const Box& b : f.others) {
    // The box in the ego frame (x forward, y left).
    const Eigen::Vector2d d = b.center - view.ego_m;
    const Eigen::Vector2d c(d.dot(h), d.dot(nl));
    const Eigen::Vector2d ax(b.axis_f.dot(h), b.axis_f.dot(nl));  // box forward axis
    const Eigen::Vector2d ay(-ax.y(), ax.x());                     // box left axis
    const double radius = std::hypot(b.half_len, b.half_wid), dist = c.norm();
    if (dist - radius > range) continue;
    // Rays that can meet the box: the angular span of its corners.
    int i0 = 0, i1 = n - 1;
    if (dist > radius + 1e-9) {
      const double theta_c = std::atan2(c.y(), c.x());
      double lo = 0.0, hi = 0.0;
      for (int sx = -1; sx <= 1; sx += 2) {
        for (int sy = -1; sy <= 1; sy += 2) {
          const Eigen::Vector2d k = c + sx * b.half_len * ax + sy * b.half_wid * ay;
          const double a = std::remainder(std::atan2(k.y(), k.x()) - theta_c, 2.0 * M_PI);
          lo = std::min(lo, a);
          hi = std::max(hi, a);
        }
      }
      i0 = int(std::ceil((theta_c + lo) / dtheta));
      i1 = int(std::floor((theta_c + hi) / dtheta));
    }
    // Ray origin in the box frame.
    const double ox = -c.dot(ax), oy = -c.dot(ay);
    for (int i = i0; i <= i1; ++i) {
      const int r = ((i % n) + n) % n;
      const double dx = ray_cos_[r] * ax.x() + ray_sin_[r] * ax.y();
      const double dy = ray_cos_[r] * ay.x() + ray_sin_[r] * ay.y();
      // Slab test.
      double t0 = 0.0, t1 = hit_m_[r];
      auto slab = [&](double o, double dd, double half) {
        if (std::abs(dd) < 1e-12) return std::abs(o) <= half;
        double ta = (-half - o) / dd, tb = (half - o) / dd;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        return t0 <= t1;
      };
      if (slab(ox, dx, b.half_len) && slab(oy, dy, b.half_wid)) hit_m_[r] = t0;
    }
  }
}

void Rasterizer::RenderLidar(const ViewFrame& view, const std::vector<Eigen::Vector2d>& route,
                             const std::vector<SignalMark>& signals, bool ground) {
  const int n = options_.lidar_rays, S = options_.image_size_px;
  const double ppm = view.pixels_per_m, range = options_.lidar_range_m;
  const double scale = 1 << kShift;
  cv::Mat& ground_ch = lidar_ch_[0];
  cv::Mat& obstacle_ch = lidar_ch_[1];
  cv::Mat& route_ch = lidar_ch_[2];

  std::memset(obstacle_ch.data, 0, obstacle_ch.total());
  for (int i = 0; i < n; ++i) {
    if (hit_m_[i] >= range) continue;
    // Ego frame (f, l) -> continuous image (u, v) -> pixel.
    const double u = view.ego_u - hit_m_[i] * ray_sin_[i] * ppm;
    const double v = view.ego_v - hit_m_[i] * ray_cos_[i] * ppm;
    const int col = int(std::floor(u)), row = int(std::floor(v));
    if (col >= 0 && col < S && row >= 0 && row < S) obstacle_ch.at<unsigned char>(row, col) = 255;
  }
  std::memset(route_ch.data, 0, route_ch.total());
  DrawRoute(route_ch, view, route, 255);

  if (ground) {
    // Ground: road surface inside the polygon the rays sweep before they stop.
    std::memset(ground_ch.data, 0, ground_ch.total());
    for (int i = 0; i < n; ++i) {
      const double u = view.ego_u - 0.5 - hit_m_[i] * ray_sin_[i] * ppm;
      const double v = view.ego_v - 0.5 - hit_m_[i] * ray_cos_[i] * ppm;
      fan_[i] = cv::Point(cvRound(u * scale), cvRound(v * scale));
    }
    const cv::Point* fan = fan_.data();
    cv::fillPoly(ground_ch, &fan, &n, 1, cv::Scalar(255), cv::LINE_8, kShift);
    unsigned char* g = ground_ch.ptr<unsigned char>();
    const unsigned char* c = classes_.ptr<unsigned char>();
    for (int p = 0; p < S * S; ++p) g[p] = c[p] ? g[p] : 0;
    cv::merge(lidar_ch_, 3, base_[kLidar]);
  }
  if (need_[kLidarNoGround]) {
    // Its empty first channel holds the stop bars: red 255, yellow 128.
    const bool bars = !signals.empty();
    if (bars) {
      std::memset(signal_ch_.data, 0, signal_ch_.total());
      DrawSignals(signal_ch_, view, signals, 255, 128);
    }
    const cv::Mat chans[3] = {bars ? signal_ch_ : zeros_, obstacle_ch, route_ch};
    cv::merge(chans, 3, base_[kLidarNoGround]);
  }
}

cv::Mat Rasterizer::ToBgr(const cv::Mat& image) {
  cv::Mat out;
  const int c = image.channels();
  if (c == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else if (c == 3) {
    cv::cvtColor(image, out, cv::COLOR_RGB2BGR);
  } else {
    // A row of RGB panels, 3 channels each, the last one zero-padded.
    const int panels = (c + 2) / 3;
    cv::Mat row(image.rows, image.cols * panels, CV_8UC3, cv::Scalar(0, 0, 0));
    std::vector<int> from_to;
    for (int ch = 0; ch < c; ++ch) {
      from_to.push_back(ch);
      from_to.push_back(ch);
    }
    cv::Mat flat(image.rows, image.cols, CV_8UC(panels * 3), cv::Scalar::all(0));
    cv::mixChannels(&image, 1, &flat, 1, from_to.data(), c);
    for (int p = 0; p < panels; ++p) {
      cv::Mat panel = row(cv::Rect(p * image.cols, 0, image.cols, image.rows));
      const int ft[6] = {3 * p, 2, 3 * p + 1, 1, 3 * p + 2, 0};  // RGB -> BGR
      cv::mixChannels(&flat, 1, &panel, 1, ft, 3);
    }
    out = row;
  }
  return out;
}

void Rasterizer::WritePng(const cv::Mat& image, const std::string& path) {
  const cv::Mat out = image.channels() == 1 ? image : ToBgr(image);
  bool ok = false;
  try {
    ok = cv::imwrite(path, out);
  } catch (const cv::Exception& e) {
    throw IoError(path, "a writable PNG path", e.what());
  }
  if (!ok) throw IoError(path, "a writable PNG path");
}

void Rasterizer::WritePngs(const std::string& path_prefix) const {
  for (const auto& im : obs_.images) WritePng(im.image, path_prefix + FileName(im.name) + ".png");
}

void WriteNetworkOverview(const RoadNetwork& net, const std::string& path, double pixels_per_m,
                          int max_side_px) {
  EGADS_CHECK(pixels_per_m > 0 && max_side_px > 0, "pixels_per_m " << pixels_per_m
                                                                    << ", max_side_px " << max_side_px);
  const double margin_m = 10.0;
  const Eigen::Vector2d lo = net.min_corner() - Eigen::Vector2d::Constant(margin_m);
  const Eigen::Vector2d hi = net.max_corner() + Eigen::Vector2d::Constant(margin_m);
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double ppm = std::min(pixels_per_m, max_side_px / extent);
  const int w = std::max(1, int(std::ceil((hi.x() - lo.x()) * ppm)));
  const int h = std::max(1, int(std::ceil((hi.y() - lo.y()) * ppm)));
  PixelAffine T;
  T.m[0][0] = ppm;
  T.m[0][1] = 0.0;
  T.m[0][2] = -lo.x() * ppm - 0.5;
  T.m[1][0] = 0.0;
  T.m[1][1] = -ppm;
  T.m[1][2] = hi.y() * ppm - 0.5;
  cv::Mat classes = cv::Mat::zeros(h, w, CV_8UC1);
  const LaneMarkings markings(net);
  std::vector<int> all(net.lanes().size());
  for (int i = 0; i < int(all.size()); ++i) all[i] = i;
  DrawLanes(net, markings, all, T, ppm, classes);
  cv::Mat rgb(h, w, CV_8UC3);
  const std::uint32_t palette[256] = {Pack(kBevOffRoad), Pack(kBevRoad), Pack(kBevMarking)};
  PaletteFill(classes, palette, rgb);
  Rasterizer::WritePng(rgb, path);
}

}  // namespace egads
