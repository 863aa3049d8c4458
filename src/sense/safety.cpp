#include "egads/sense/safety.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "egads/common/error.h"

namespace egads {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Half extent of box (heading h, normal n, half sizes hl, hw) along axis u.
double Radius(const Eigen::Vector2d& h, const Eigen::Vector2d& n, double hl, double hw,
              const Eigen::Vector2d& u) {
  return hl * std::abs(h.dot(u)) + hw * std::abs(n.dot(u));
}

// Times at which |p + v·τ| <= h holds, for τ >= 0: [entry, exit]; both inf
// when it never does.
struct Window {
  double entry = kInf;
  double exit = kInf;
};

Window OverlapWindow(double p, double v, double h) {
  if (std::abs(p) < h) {
    if (v > 0) return {0.0, (h - p) / v};
    if (v < 0) return {0.0, (-h - p) / v};
    return {0.0, kInf};
  }
  if (p * v >= 0.0) return {};  // moving apart, or not moving
  return {(std::abs(p) - h) / std::abs(v), (std::abs(p) + h) / std::abs(v)};
}

void ValidateTiers(const std::string& key, const std::array<double, 3>& thresholds,
                   const std::array<double, 3>& penalties) {
  for (int i = 0; i < 3; ++i) {
    const double t = thresholds[i];
    if (!(t > 0.0) || !std::isfinite(t) || (i > 0 && !(t < thresholds[i - 1]))) {
      throw ConfigError("safety." + key + "_thresholds_s[" + std::to_string(i) + "]", FormatValue(t),
                        "finite numbers > 0, strictly decreasing");
    }
    if (!(penalties[i] <= 0.0) || !std::isfinite(penalties[i])) {
      throw ConfigError("safety." + key + "_penalties[" + std::to_string(i) + "]",
                        FormatValue(penalties[i]), "a finite number <= 0");
    }
  }
}

void RequireNonNegative(const std::string& key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw ConfigError(key, FormatValue(v), "a finite number >= 0");
}

// The route ahead of the ego, from the ego's segment on, as far as `reach_m`
// of arc length past the ego: where a point projects on it.
class RouteAhead {
 public:
  RouteAhead(const std::vector<Eigen::Vector2d>& route_m, int segment, const Eigen::Vector2d& ego, double reach_m)
      : route_(route_m), first_(segment) {
    const int last = static_cast<int>(route_m.size()) - 2;
    start_s_.push_back(0.0);
    const double end_s = (route_m[first_ + 1] - route_m[first_]).norm() + reach_m;  // past the ego by reach_m
    for (int k = first_; k <= last && start_s_.back() < end_s; ++k)
      start_s_.push_back(start_s_.back() + (route_m[k + 1] - route_m[k]).norm());
    ego_ = Project(ego);
  }

  struct Place {
    double s = 0.0;       // arc length from the start of the ego's segment
    double offset = 0.0;  // signed, + = left of the route
    Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();
    double distance = kInf;
  };

  // The nearest point of the window to p.
  Place Project(const Eigen::Vector2d& p) const {
    Place best;
    for (size_t i = 0; i + 1 < start_s_.size(); ++i) {
      const Eigen::Vector2d& a = route_[first_ + i];
      const Eigen::Vector2d ab = route_[first_ + i + 1] - a;
      const double len = ab.norm();
      if (!(len > 1e-9)) continue;
      const Eigen::Vector2d t = ab / len;
      const double along = std::clamp((p - a).dot(t), 0.0, len);
      const Eigen::Vector2d q = a + along * t;
      const double dist = (p - q).norm();
      if (dist < best.distance) {
        best.distance = dist;
        best.s = start_s_[i] + along;
        best.tangent = t;
        // Signed distance, not the normal component: past a segment's end
        // (a corner, the route's end) a point straight on is off the path.
        best.offset = std::copysign(dist, (p - q).dot(Eigen::Vector2d(-t.y(), t.x())));
      }
    }
    return best;
  }

  const Place& ego() const { return ego_; }

 private:
  const std::vector<Eigen::Vector2d>& route_;
  int first_;
  std::vector<double> start_s_;  // arc length at the start of each window segment, and at its end
  Place ego_;
};

}  // namespace

bool BoxesOverlap(const VehicleState& a, const VehicleState& b, double margin_m) {
  const Eigen::Vector2d ha = a.Heading(), hb = b.Heading();
  const Eigen::Vector2d na(-ha.y(), ha.x()), nb(-hb.y(), hb.x());
  const double a_hl = 0.5 * a.length_m + margin_m, a_hw = 0.5 * a.width_m + margin_m;
  const double b_hl = 0.5 * b.length_m, b_hw = 0.5 * b.width_m;
  const Eigen::Vector2d d = b.center_m - a.center_m;
  for (const Eigen::Vector2d& u : {ha, na, hb, nb}) {
    const double reach = Radius(ha, na, a_hl, a_hw, u) + Radius(hb, nb, b_hl, b_hw, u);
    if (std::abs(d.dot(u)) >= reach) return false;  // separating axis found
  }
  return true;
}

std::optional<std::string> FindCollision(const VehicleState& ego,
                                         const std::vector<VehicleState>& others, double margin_m) {
  for (const VehicleState& o : others) {
    if (!ego.id.empty() && o.id == ego.id) continue;
    if (BoxesOverlap(ego, o, margin_m)) return o.id;
  }
  return std::nullopt;
}

std::optional<RouteFrame> RouteFrameAt(const std::vector<Eigen::Vector2d>& route_m,
                                       const Eigen::Vector2d& p) {
  const int n = static_cast<int>(route_m.size());
  if (n < 2) return std::nullopt;
  int nearest = 0;
  double best = kInf;
  for (int i = 0; i < n; ++i) {
    const double d2 = (route_m[i] - p).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = i;
    }
  }
  int seg;
  if (nearest == 0) {
    seg = 0;
  } else if (nearest == n - 1) {
    seg = n - 2;
  } else {
    const double prev = (route_m[nearest - 1] - p).squaredNorm();
    const double next = (route_m[nearest + 1] - p).squaredNorm();
    seg = next <= prev ? nearest : nearest - 1;
  }
  const Eigen::Vector2d dir = route_m[seg + 1] - route_m[seg];
  const double len = dir.norm();
  if (!(len > 1e-9)) return std::nullopt;
  RouteFrame f;
  f.tangent = dir / len;
  f.normal = {-f.tangent.y(), f.tangent.x()};
  f.segment = seg;
  return f;
}

void TtcOptions::Validate() const {
  RequireNonNegative("safety.range_m", range_m);
  RequireNonNegative("safety.front_corridor_margin_m", front_corridor_margin_m);
  RequireNonNegative("safety.max_lateral_gap_m", max_lateral_gap_m);
  RequireNonNegative("safety.lateral_window_m", lateral_window_m);
  if (!(leader_max_angle_deg >= 0.0 && leader_max_angle_deg <= 180.0)) {
    throw ConfigError("safety.leader_max_angle_deg", FormatValue(leader_max_angle_deg), "an angle in [0, 180] degrees");
  }
  if (!(lateral_c_s >= 5.0 && lateral_c_s <= 7.0)) {
    throw ConfigError("safety.lateral_c_s", FormatValue(lateral_c_s), "a number in [5, 7]");
  }
  ValidateTiers("front", front_thresholds_s, front_penalties);
  ValidateTiers("lateral", lateral_thresholds_s, lateral_penalties);
}

double FrontTtcPenalty(std::optional<double> ttc_s, const TtcOptions& options) {
  if (!ttc_s) return 0.0;
  for (int i = 2; i >= 0; --i) {
    if (*ttc_s <= options.front_thresholds_s[i]) return options.front_penalties[i];
  }
  return 0.0;
}

double LateralTtcPenalty(std::optional<double> ttc_s, const TtcOptions& options) {
  if (!ttc_s) return 0.0;
  for (int i = 2; i >= 0; --i) {
    if (*ttc_s < options.lateral_thresholds_s[i]) return options.lateral_penalties[i];
  }
  return 0.0;
}

SafetyResult ComputeTtc(const VehicleState& ego, const std::vector<VehicleState>& others,
                        const std::vector<Eigen::Vector2d>& route_m, const TtcOptions& options) {
  options.Validate();
  RouteFrame frame;
  if (auto f = RouteFrameAt(route_m, ego.center_m)) {
    frame = *f;
  } else {
    frame.tangent = ego.Heading();
    frame.normal = {-frame.tangent.y(), frame.tangent.x()};
  }
  const Eigen::Vector2d& t = frame.tangent;
  const Eigen::Vector2d& n = frame.normal;
  const Eigen::Vector2d v_ego = ego.Velocity();
  const double c = options.lateral_c_s;

  std::optional<RouteAhead> ahead;
  const bool along_route = options.front_corridor != FrontCorridor::kStraight;
  const double leader_min_cos = std::cos(options.leader_max_angle_deg * M_PI / 180.0);
  if (along_route && frame.segment >= 0)
    ahead.emplace(route_m, frame.segment, ego.center_m, options.range_m);

  double best_front = kInf, best_lateral = kInf;
  SafetyResult r;
  auto offer_front = [&](double ttc, const std::string& id) {
    if (ttc < best_front) {
      best_front = ttc;
      r.front_ttc_s = ttc;
      r.front_vehicle_id = id;
    }
  };
  for (const VehicleState& o : others) {
    if (!ego.id.empty() && o.id == ego.id) continue;
    const Eigen::Vector2d d = o.center_m - ego.center_m;
    if (d.norm() > options.range_m) continue;
    const Eigen::Vector2d v_rel = o.Velocity() - v_ego;
    const double d_t = d.dot(t), d_n = d.dot(n);
    const double v_t = v_rel.dot(t), v_n = v_rel.dot(n);
    const double h_t = 0.5 * (ego.length_m + o.length_m);
    const double h_n = 0.5 * (ego.width_m + o.width_m);
    const double lateral_gap = std::abs(d_n) - h_n;

    if (ahead) {
      // The corridor along the route's path.
      const RouteAhead::Place p = ahead->Project(o.center_m);
      const bool leader = options.front_corridor != FrontCorridor::kRouteLeader ||
                          o.Heading().dot(p.tangent) >= leader_min_cos;
      if (leader && std::abs(p.offset - ahead->ego().offset) - h_n <= options.front_corridor_margin_m) {
        const double along = p.s - ahead->ego().s;
        if (along <= 0.0) continue;
        double other_along = o.Velocity().dot(p.tangent);
        if (options.front_corridor == FrontCorridor::kRouteYield) other_along = std::max(0.0, other_along);
        const double closing = v_ego.dot(ahead->ego().tangent) - other_along;
        if (closing > 0.0) offer_front(std::max(0.0, along - h_t) / closing, o.id);
        continue;
      }
    } else if (lateral_gap <= options.front_corridor_margin_m) {
      // In the straight corridor: front TTC for vehicles ahead.
      if (d_t <= 0.0) continue;
      const double closing = -v_t;
      if (closing > 0.0) offer_front(std::max(0.0, d_t - h_t) / closing, o.id);
      continue;
    }

    // Beside the corridor: lateral TTC.
    if (lateral_gap > options.max_lateral_gap_m) continue;
    if (std::abs(d_t) - h_t > options.lateral_window_m) continue;
    const Window lon = OverlapWindow(d_t, v_t, h_t);
    const Window lat = OverlapWindow(d_n, v_n, h_n);
    const double nu_g = lon.entry, mu_a = lat.entry;
    const double first_both = std::max(nu_g, mu_a);
    const double z = first_both < std::min(lon.exit, lat.exit) ? first_both : kInf;
    double l = z;
    if (nu_g <= c - 3.5 && mu_a <= c - 3.0) {
      l = std::min(z, c - 3.0);
    } else if (nu_g <= c - 3.0 && mu_a <= c - 2.0) {
      l = std::min(z, c - 1.8);
    } else if (nu_g <= c - 1.5 && mu_a <= c - 0.5) {
      l = std::min(z, c + 1.0);
    }
    if (std::isfinite(l) && l < best_lateral) {
      best_lateral = l;
      r.lateral_ttc_s = l;
      r.lateral_vehicle_id = o.id;
    }
  }
  r.front_penalty = FrontTtcPenalty(r.front_ttc_s, options);
  r.lateral_penalty = LateralTtcPenalty(r.lateral_ttc_s, options);
  return r;
}

}  // namespace egads
