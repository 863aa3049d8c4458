#include "egads/demo/convert.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <unordered_map>

#include "egads/common/error.h"
#include "egads/demo/dataset.h"
#include "egads/demo/fcd_reader.h"
#include "egads/demo/record.h"
#include "egads/sense/rasterizer.h"

namespace egads::demo {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Sideways in one 0.1 s step: a lane change SUMO made at once (a lane is ~3 m).
constexpr double kMaxLateralStepM = 1.0;

// One ego's trajectory as read so far, with the vehicles near it.
struct Track {
  std::string id;
  std::vector<VehicleState> states;
  std::vector<std::vector<VehicleState>> neighbours;
  std::vector<std::string> edges;  // normal edges driven, in order (from the FCD's lane attribute)
  long first_line = 0;
  double last_time_s = 0;
  bool vanished = false;           // left the simulation (arrived) rather than the window ending
};

std::string EdgeOfLane(const std::string& lane) {
  const size_t cut = lane.rfind('_');
  return cut == std::string::npos ? lane : lane.substr(0, cut);
}

class Converter {
 public:
  Converter(const ConvertOptions& options, DatasetWriter* writer, ConvertStats* stats,
            const std::function<void(const std::string&)>& log)
      : options_(options),
        net_(ReadNetFile(options.env.net_file)),
        roads_(net_.DrivableLanes()),
        planner_(net_),
        raster_(roads_, options.env.obs),
        writer_(writer),
        stats_(stats),
        log_(log) {}

  void Run(const ConvertSource& source) {
    source_ = &source;
    ReadSizes(source.manifest);
    const bool windowed = source.manifest.is_object();
    const double t_begin = windowed ? source.manifest.at("start_time_s").get<double>() - 1e-6 : -1e300;
    const double t_end = windowed ? source.manifest.at("end_time_s").get<double>() + 1e-6 : 1e300;
    const std::set<std::string> wanted(source.ego_ids.begin(), source.ego_ids.end());
    std::set<std::string> seen;
    std::map<std::string, Track> active;
    FcdReader fcd(source.fcd);
    FcdTimestep step;
    std::vector<VehicleState> all;
    while (fcd.Next(&step)) {
      ++stats_->fcd_timesteps;
      if (step.time_s < t_begin) continue;
      if (step.time_s > t_end) break;
      all.clear();
      for (const FcdVehicle& v : step.vehicles) all.push_back(StateOf(v));
      std::set<std::string> present;
      for (size_t i = 0; i < step.vehicles.size(); ++i) {
        const FcdVehicle& v = step.vehicles[i];
        if (!(source.all || wanted.count(v.id) || (!source.ego_type.empty() && v.type == source.ego_type))) continue;
        seen.insert(v.id);
        present.insert(v.id);
        auto [it, fresh] = active.try_emplace(v.id);
        Track& t = it->second;
        if (fresh) Start(&t, v, all[i]);
        if (!fresh && std::abs(step.time_s - t.last_time_s - options_.env.ego.dt_s) > 1e-6)
          throw IoError(source.fcd + ":" + std::to_string(step.line),
                        "timesteps " + FormatValue(options_.env.ego.dt_s) +
                            " s apart, the agent's step (run sumo with --step-length " +
                            FormatValue(options_.env.ego.dt_s) + " and no --device.fcd.period)",
                        "vehicle '" + v.id + "' at " + FormatValue(t.last_time_s) + " s and then at " +
                            FormatValue(step.time_s) + " s");
        t.last_time_s = step.time_s;
        t.states.push_back(all[i]);
        t.neighbours.emplace_back();
        std::vector<VehicleState> others;
        others.reserve(all.size());
        for (size_t j = 0; j < all.size(); ++j)
          if (j != i) others.push_back(all[j]);
        SelectNearby(others, all[i], options_.env.neighbour_range_m, options_.env.level_separation_m,
                     &t.neighbours.back());
        if (!v.lane.empty() && v.lane[0] != ':') {
          const std::string edge = EdgeOfLane(v.lane);
          if (t.edges.empty() || t.edges.back() != edge) t.edges.push_back(edge);
        }
      }
      for (auto it = active.begin(); it != active.end();) {
        if (present.count(it->first)) {
          ++it;
          continue;
        }
        it->second.vanished = true;
        Finish(&it->second);
        it = active.erase(it);
      }
    }
    stats_->fcd_bytes += fcd.bytes_read();
    for (auto& [id, track] : active) Finish(&track);
    for (const std::string& id : wanted)
      if (!seen.count(id))
        throw IoError(source.fcd, "a vehicle with id '" + id + "' (the --ego asked for it; no <vehicle id=\"" + id +
                                      "\"> in the file" + (windowed ? " within the manifest's time window" : "") + ")");
    if (!source.ego_type.empty() && seen.empty())
      throw IoError(source.fcd, "vehicles of type '" + source.ego_type + "' (--ego-type)");
  }

 private:
  VehicleState StateOf(const FcdVehicle& v) const {
    VehicleState s;
    s.id = v.id;
    auto size = sizes_.find(v.id);
    s.length_m = size == sizes_.end() ? options_.default_length_m : size->second.first;
    s.width_m = size == sizes_.end() ? options_.default_width_m : size->second.second;
    s.yaw_rad = YawFromSumoAngle(v.angle_deg);
    s.center_m = Eigen::Vector2d(v.x, v.y) - 0.5 * s.length_m * s.Heading();  // FCD gives the front bumper
    s.speed_mps = v.speed_mps;
    s.z_m = v.z;
    return s;
  }

  // The manifest's vehicle sizes, read once per source rather than per vehicle and step.
  void ReadSizes(const nlohmann::json& manifest) {
    sizes_.clear();
    if (!manifest.is_object() || !manifest.contains("vehicle_sizes")) return;
    for (const auto& [id, size] : manifest.at("vehicle_sizes").items())
      sizes_[id] = {size.value("length_m", options_.default_length_m), size.value("width_m", options_.default_width_m)};
  }

  void Start(Track* t, const FcdVehicle& v, const VehicleState& s) {
    t->id = v.id;
    t->first_line = v.line;
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(20.0);
    if (roads_.LanesInBox(s.center_m - r, s.center_m + r).empty())
      throw IoError(source_->fcd + ":" + std::to_string(v.line),
                    "vehicle '" + v.id + "' on the network " + options_.env.net_file + " (it is at (" +
                        FormatValue(v.x) + ", " + FormatValue(v.y) +
                        "), 20+ m from every lane: is the FCD from another network?)");
  }

  Route RouteOf(const Track& t) const {
    std::vector<std::string> edges = t.edges;
    if (source_->manifest.is_object()) edges = source_->manifest.at("route_edges").get<std::vector<std::string>>();
    if (edges.empty())
      throw IoError(source_->fcd, "a 'lane' attribute on the <vehicle> elements of '" + t.id +
                                      "' (it gives the route; a `demo record` manifest names it otherwise)");
    try {
      return planner_.MakeRoute(edges);
    } catch (const ConfigError& e) {
      throw IoError(source_->fcd, "a route of '" + t.id + "' along connected edges of " + options_.env.net_file,
                    e.what());
    }
  }

  // SUMO changes lanes in one step unless run with --lanechange.duration,
  // and teleports stuck vehicles: a jump no car can drive. Each piece
  // between jumps becomes an episode of its own.
  bool Jump(const VehicleState& a, const VehicleState& b) const {
    const Eigen::Vector2d d = b.center_m - a.center_m;
    const Eigen::Vector2d h = a.Heading();
    const double lateral = std::abs(h.x() * d.y() - h.y() * d.x());
    const double reach = std::max(a.speed_mps, b.speed_mps) * options_.env.ego.dt_s + 1.0;
    return lateral > kMaxLateralStepM || d.norm() > reach;
  }

  void Finish(Track* t) {
    std::vector<size_t> cuts = {0};  // first state of every piece
    for (size_t k = 1; k < t->states.size(); ++k)
      if (Jump(t->states[k - 1], t->states[k])) cuts.push_back(k);
    stats_->split_jumps += static_cast<int>(cuts.size()) - 1;
    if (cuts.size() == 1) {
      FinishPiece(t);
    } else {
      cuts.push_back(t->states.size());
      for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        Track piece;
        piece.id = t->id;
        piece.edges = t->edges;
        piece.vanished = t->vanished && i + 2 == cuts.size();
        piece.states.assign(t->states.begin() + cuts[i], t->states.begin() + cuts[i + 1]);
        piece.neighbours.assign(t->neighbours.begin() + cuts[i], t->neighbours.begin() + cuts[i + 1]);
        FinishPiece(&piece);
      }
    }
    t->states.clear();
    t->neighbours.clear();
  }

  void FinishPiece(Track* t) {
    const std::string where = source_->fcd + ": " + t->id;
    if (static_cast<int>(t->states.size()) - 1 < options_.min_steps) {
      stats_->skipped.push_back(where + ": " + std::to_string(t->states.size()) + " states, fewer than " +
                                std::to_string(options_.min_steps + 1));
      return;
    }
    const Route route = RouteOf(*t);
    auto t0 = Clock::now();
    ActionFit fit = FitActions(t->states, options_.env.ego, options_.fit);
    stats_->fit_seconds += SecondsSince(t0);
    const int kept_steps = KeptSteps(*t, &fit);
    if (kept_steps < options_.min_steps) {
      stats_->skipped.push_back(where + ": the fitted actions lose the track after " + std::to_string(kept_steps) +
                                " steps (> " + FormatValue(options_.max_fit_error_m) + " m)");
      return;
    }
    if (kept_steps < static_cast<int>(fit.actions.size())) {
      ++stats_->cut_episodes;
      fit.actions.resize(static_cast<size_t>(kept_steps));
    }

    DemoEpisode e;
    e.net = options_.env.net_file;
    e.source = source_->fcd;
    e.ego_id = t->id;
    e.fit_rms_position_m = fit.rms_position_m;
    e.fit_rms_heading_rad = fit.rms_heading_rad;
    e.fit_rms_speed_mps = fit.rms_speed_mps;
    e.fit_max_position_m = fit.max_position_m;
    e.obs_options = ObsOptionsJson(options_.env.obs);
    Score(*t, route, fit, &e);
    Render(*t, route, e.steps(), &e);
    writer_->Add(e);
    ++stats_->episodes;
    stats_->steps += e.steps();
    stats_->worst_rms_position_m = std::max(stats_->worst_rms_position_m, fit.rms_position_m);
    stats_->worst_max_position_m = std::max(stats_->worst_max_position_m, fit.max_position_m);
    if (log_)
      log_("episode " + std::to_string(stats_->episodes - 1) + ": " + where + ", " + std::to_string(e.steps()) +
           " steps, fit RMS " + FormatValue(fit.rms_position_m) + " m (max " + FormatValue(fit.max_position_m) + " m)");
  }

  // Steps before the first state the fit misses by more than
  // max_fit_error_m; the fit's error figures are recomputed over them.
  int KeptSteps(const Track& t, ActionFit* fit) const {
    const auto& err = fit->position_error_m;
    size_t k = 0;
    while (k < err.size() && err[k] <= options_.max_fit_error_m) ++k;
    const int steps = static_cast<int>(k) - 1;  // states 0 .. k-1 kept
    if (steps < 1 || steps == static_cast<int>(fit->actions.size())) return std::max(steps, 0);
    double sq_pos = 0, sq_heading = 0, sq_speed = 0, worst = 0;
    for (size_t i = 0; i < k; ++i) {
      sq_pos += err[i] * err[i];
      worst = std::max(worst, err[i]);
      const double dh = std::remainder(fit->fitted[i].yaw_rad - t.states[i].yaw_rad, 2 * M_PI);
      const double dv = fit->fitted[i].speed_mps - t.states[i].speed_mps;
      sq_heading += dh * dh;
      sq_speed += dv * dv;
    }
    fit->rms_position_m = std::sqrt(sq_pos / k);
    fit->rms_heading_rad = std::sqrt(sq_heading / k);
    fit->rms_speed_mps = std::sqrt(sq_speed / k);
    fit->max_position_m = worst;
    return steps;
  }

  // Rewards, TTCs and flags by the environment's own scorer, the ego driven
  // by the fitted actions through our bicycle model for the actuation terms.
  void Score(const Track& t, const Route& route, const ActionFit& fit, DemoEpisode* e) const {
    StepScorer scorer(roads_, options_.env);
    scorer.Reset(route, t.states[0]);
    EgoVehicle model(options_.env.ego);
    model.Reset(t.states[0]);
    const int n = static_cast<int>(fit.actions.size());
    const bool whole_track = n + 1 == static_cast<int>(t.states.size());
    auto info = [&](const char* name, double v) { e->infos[name].push_back(static_cast<float>(v)); };
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d a = fit.actions[k];
      model.Step(a.x(), a.y());
      Actuation act{.accel_mps2 = model.accel_mps2(),
                    .steer_rad = model.actual_steer_rad(),
                    .commanded_steer_rad = model.commanded_steer_rad(),
                    .action = a};
      StepResult r;
      scorer.Score(t.states[k], t.states[k + 1], t.neighbours[k + 1], act, t.vanished && whole_track && k == n - 1, &r);
      e->actions.push_back(static_cast<float>(a.x()));
      e->actions.push_back(static_cast<float>(a.y()));
      e->rewards.push_back(static_cast<float>(options_.training_reward(r.reward)));
      const bool truncated = r.reason == TerminationReason::kMaxSteps || (!r.done && k == n - 1);
      e->terminations.push_back(IsTerminal(r));
      e->truncations.push_back(truncated);
      const RewardTerms& w = r.reward;
      for (auto [name, v] : {std::pair{"f1", w.f1}, {"f2", w.f2}, {"r_c", w.r_c}, {"v_lon", w.v_lon},
                             {"r_f", w.r_f}, {"r_o", w.r_o}, {"steer_sq", w.steer_sq}, {"r_lat", w.r_lat},
                             {"r_ft", w.r_ft}, {"r_lt", w.r_lt}, {"r_sc", w.r_sc}, {"r_lane", w.r_lane}})
        info(name, v);
      const VehicleState& s = t.states[k + 1];
      const VehicleState& f = fit.fitted[k + 1];
      info("speed_mps", s.speed_mps);
      info("lateral_offset_m", r.lateral_offset_m);
      info("front_ttc_s", r.safety.front_ttc_s.value_or(-1.0));  // -1: nobody closing in
      info("lateral_ttc_s", r.safety.lateral_ttc_s.value_or(-1.0));
      info("x_m", s.center_m.x());
      info("y_m", s.center_m.y());
      info("yaw_rad", s.yaw_rad);
      info("fit_x_m", f.center_m.x());
      info("fit_y_m", f.center_m.y());
      info("fit_yaw_rad", f.yaw_rad);
      info("fit_speed_mps", f.speed_mps);
      info("fit_position_error_m", fit.position_error_m[k + 1]);
      info("accel_mps2", act.accel_mps2);
      info("steer_rad", act.steer_rad);
      info("out_of_lane_m", scorer.out_of_lane_distance_m());
      info("termination_reason", static_cast<double>(r.reason));
      if (r.done) break;
    }
  }

  void Render(const Track& t, const Route& route, int steps, DemoEpisode* e) {
    auto t0 = Clock::now();
    raster_.Reset();
    e->height = e->width = options_.env.obs.image_size_px;
    // What the gauges show at frame k: the fitted wheel angle and the
    // distance out of lane after step k - 1.
    const std::vector<float>& steer = e->infos["steer_rad"];
    const std::vector<float>& out_of_lane = e->infos["out_of_lane_m"];
    auto after_step = [&](const std::vector<float>& v, int k) {
      return k == 0 || v.empty() ? 0.0 : double(v[std::min<size_t>(k - 1, v.size() - 1)]);
    };
    for (int k = 0; k <= steps; ++k) {
      const EgoGauges gauges{.steer_rad = after_step(steer, k), .out_of_lane_m = after_step(out_of_lane, k)};
      const Observation& obs = raster_.Render(t.states[k], t.neighbours[k], route.polyline_m, {}, gauges);
      for (const NamedImage& img : obs.images) {
        e->channels[img.name] = img.image.channels();
        auto& bytes = e->observations[img.name];
        bytes.insert(bytes.end(), img.image.data, img.image.data + img.image.total() * img.image.elemSize());
      }
    }
    stats_->render_seconds += SecondsSince(t0);
  }

  const ConvertOptions& options_;
  NetFile net_;
  RoadNetwork roads_;
  RoutePlanner planner_;
  Rasterizer raster_;
  DatasetWriter* writer_;
  ConvertStats* stats_;
  const std::function<void(const std::string&)>& log_;
  const ConvertSource* source_ = nullptr;
  std::unordered_map<std::string, std::pair<double, double>> sizes_;  // vehicle id -> (length, width)
};

}  // namespace

std::vector<ConvertSource> SourcesFromRecordDir(const std::string& dir) {
  std::vector<ConvertSource> sources;
  for (nlohmann::json& m : ReadManifests(dir)) {
    ConvertSource s;
    s.fcd = (fs::path(dir) / m.at("fcd").get<std::string>()).string();
    s.ego_ids = {m.at("ego_id").get<std::string>()};
    s.manifest = std::move(m);
    sources.push_back(std::move(s));
  }
  return sources;
}

ConvertStats ConvertFcd(const ConvertOptions& options, const std::function<void(const std::string&)>& log) {
  options.env.Validate();
  if (options.env.obs.types.empty()) throw ConfigError("--obs", "", "at least one observation type");
  if (options.env.obs.traffic_lights)
    throw ConfigError("env.traffic_lights", "1", "0: an FCD recording holds no traffic light states to draw");
  if (options.sources.empty()) throw ConfigError("--fcd", "", "at least one FCD file");
  if (options.out.empty()) throw ConfigError("--out", "", "the path of the .h5 dataset to write");
  for (const ConvertSource& s : options.sources)
    if (!s.all && s.ego_ids.empty() && s.ego_type.empty())
      throw ConfigError("--ego", "", "an ego id, --ego-type or --all for " + s.fcd);
  auto t0 = Clock::now();
  ConvertStats stats;
  DatasetWriter writer(options.out, {{"net", options.env.net_file},
                                     {"obs_options", ObsOptionsJson(options.env.obs).dump()},
                                     {"sources", static_cast<int>(options.sources.size())}});
  Converter converter(options, &writer, &stats, log);
  for (const ConvertSource& s : options.sources) converter.Run(s);
  if (stats.episodes == 0) {
    std::string why;
    for (const std::string& w : stats.skipped) why += (why.empty() ? "" : "; ") + w;
    throw IoError(options.sources.front().fcd, "at least one ego trajectory of " +
                                                   std::to_string(options.min_steps + 1) + "+ states to convert",
                  why);
  }
  writer.Close();
  stats.seconds = SecondsSince(t0);
  return stats;
}

}  // namespace egads::demo
