#include "egads/train/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "egads/common/atomic_file.h"
#include "egads/common/error.h"
#include "egads/train/evaluate.h"
#include "egads/train/plot.h"

namespace egads {
namespace {

namespace fs = std::filesystem;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// "0.44 ± 0.07": a rate over n episodes with its standard error sqrt(p (1 - p) / n).
std::string RateWithError(double p, int64_t n) {
  const double se = n > 0 ? std::sqrt(std::max(0.0, p * (1.0 - p)) / static_cast<double>(n)) : 0.0;
  return FormatFixed(p, 2) + " ± " + FormatFixed(se, 2);
}

// "0.27 ± 0.24": the mean and the standard deviation over seeds ("0.44 ± —" for one).
std::string MeanAndSd(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  if (v.size() < 2) return FormatFixed(mean, 2) + " ± —";
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return FormatFixed(mean, 2) + " ± " + FormatFixed(std::sqrt(ss / static_cast<double>(v.size() - 1)), 2);
}

// RUN/final_eval.json: `egads eval --json` output, one network.
std::optional<Summary> ReadFinalEval(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object() || j.size() != 1) throw std::invalid_argument("not one network's result");
    return Summary::FromJson(j.begin().value().at("summary"));
  } catch (const std::exception& e) {
    throw IoError(path, "the JSON of `egads eval --json` on one network (a study's final evaluation)", e.what());
  }
}

}  // namespace

RunCurve ReadRunCurve(const StudyRun& run) {
  RunCurve c;
  c.run = run;
  const std::string config_path = run.dir + "/config.json";
  if (std::ifstream cfg(config_path); cfg) {
    try {
      nlohmann::json j = nlohmann::json::parse(cfg);
      c.total_steps = j.at("train").at("total_steps").get<int64_t>();
    } catch (const nlohmann::json::exception& e) {
      throw IoError(config_path, "the config.json of a training run", e.what());
    }
  }
  const std::string path = run.dir + "/metrics.jsonl";
  std::ifstream in(path);
  if (!in) return c;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error&) {
      // A run killed mid-write leaves a partial last line: tolerated there only.
      if (in.peek() == std::char_traits<char>::eof()) break;
      throw IoError(path, "one JSON object per line", "line " + std::to_string(line_no));
    }
    c.env_steps = std::max(c.env_steps, j.value("env_steps", int64_t{0}));
    if (j.value("kind", "") != "eval" || !j.contains("summary")) continue;
    const nlohmann::json& s = j["summary"];
    EvalPoint p;
    p.env_steps = j.value("env_steps", int64_t{0});
    p.episodes = j.value("episodes", int64_t{0});
    p.wall_s = j.value("wall_s", 0.0);
    p.asd_m = s.value("ASD", 0.0);
    p.ds = s.value("DS", 0.0);
    p.ar = s.value("AR", 0.0);
    p.off_road_rate = s.value("OR", 0.0);
    p.collision_rate = s.value("collision_rate", 0.0);
    p.route_completion = s.value("route_completion", 0.0);
    p.stuck_rate = OptionalShare(s, "stuck_rate");
    p.destination_rate = OptionalShare(s, "destination_rate");
    c.evals.push_back(p);
  }
  c.final_eval = ReadFinalEval(run.dir + "/final_eval.json");
  c.final_eval_best = ReadFinalEval(run.dir + "/final_eval_best.json");
  if (const std::optional<BestCheckpoint> best = ReadBestCheckpoint(run.dir)) c.best_env_steps = best->env_steps;
  return c;
}

std::optional<Milestone> FirstReach(const std::vector<EvalPoint>& evals, double asd_m) {
  for (const EvalPoint& p : evals)
    if (p.asd_m >= asd_m) return Milestone{p.episodes, p.env_steps, p.wall_s / 3600.0};
  return std::nullopt;
}

nlohmann::json StudyToJson(const std::vector<RunCurve>& curves, const std::vector<double>& thresholds) {
  nlohmann::json runs = nlohmann::json::array();
  for (const RunCurve& c : curves) {
    nlohmann::json r = {{"name", c.run.Name()},         {"config", c.run.config},   {"seed", c.run.seed},
                        {"dir", c.run.dir},             {"env_steps", c.env_steps}, {"total_steps", c.total_steps},
                        {"finished", c.finished()},     {"evals", nlohmann::json::array()}};
    for (const EvalPoint& p : c.evals)
      r["evals"].push_back({{"env_steps", p.env_steps}, {"episodes", p.episodes}, {"wall_s", p.wall_s},
                            {"ASD", p.asd_m}, {"DS", p.ds}, {"AR", p.ar}, {"OR", p.off_road_rate},
                            {"collision_rate", p.collision_rate}, {"route_completion", p.route_completion},
                            {"stuck_rate", p.stuck_rate}, {"destination_rate", p.destination_rate}});
    nlohmann::json reach = nlohmann::json::object();
    for (double t : thresholds) {
      std::optional<Milestone> m = FirstReach(c.evals, t);
      reach[FormatFixed(t, 0)] = m ? nlohmann::json{{"episodes", m->episodes}, {"env_steps", m->env_steps},
                                              {"wall_h", m->wall_h}}
                             : nlohmann::json(nullptr);
    }
    r["first_reach_asd_m"] = reach;
    r["final_eval"] = c.final_eval ? c.final_eval->ToJson() : nlohmann::json(nullptr);
    r["final_eval_best"] = c.final_eval_best ? c.final_eval_best->ToJson() : nlohmann::json(nullptr);
    r["best_env_steps"] = c.best_env_steps ? nlohmann::json(*c.best_env_steps) : nlohmann::json(nullptr);
    runs.push_back(r);
  }
  return {{"thresholds_m", thresholds}, {"runs", runs}};
}

std::string StudyMarkdown(const std::vector<RunCurve>& curves, const std::vector<double>& thresholds) {
  std::ostringstream md;
  md << "Episodes / env steps / wall hours to the first evaluation with ASD >= the threshold (\"—\" = not reached).\n\n";
  md << "| run | env steps |";
  for (double t : thresholds) md << " ASD " << FormatFixed(t, 0) << " m |";
  const bool any_final = std::any_of(curves.begin(), curves.end(), [](const RunCurve& c) { return c.final_eval.has_value(); });
  const bool any_best =
      std::any_of(curves.begin(), curves.end(), [](const RunCurve& c) { return c.final_eval_best.has_value(); });
  md << " last ASD (m) | last DS | last OR | last collision rate |";
  if (any_final) md << " final eval: ASD (m) / OR / collision rate (episodes) |";
  if (any_best) md << " best checkpoint (env steps): ASD (m) / OR / collision rate (episodes) |";
  md << "\n|---|---:|";
  for (size_t i = 0; i < thresholds.size(); ++i) md << "---:|";
  md << "---:|---:|---:|---:|" << (any_final ? "---:|" : "") << (any_best ? "---:|" : "") << "\n";
  auto summary_cell = [](const std::optional<Summary>& s) {
    if (!s) return std::string(" — |");
    std::ostringstream cell;
    cell << " " << FormatFixed(s->avg_safe_distance_m, 1) << " / " << FormatFixed(s->off_road_rate, 2) << " / "
         << FormatFixed(s->collision_rate, 2) << " (" << s->episodes << ") |";
    return cell.str();
  };
  auto final_cell = [&](const RunCurve& c) {
    std::string cells = any_final ? summary_cell(c.final_eval) : "";
    if (any_best) {
      const std::string best = summary_cell(c.final_eval_best);
      cells += c.final_eval_best && c.best_env_steps ? " (" + std::to_string(*c.best_env_steps) + ")" + best : best;
    }
    return cells;
  };
  for (const RunCurve& c : curves) {
    const char* status = c.finished() ? "" : c.env_steps == 0 ? " (not started)" : " (unfinished)";
    md << "| " << c.run.Name() << " | " << c.env_steps << status << " |";
    for (double t : thresholds) {
      std::optional<Milestone> m = FirstReach(c.evals, t);
      md << " " << (m ? std::to_string(m->episodes) + " / " + std::to_string(m->env_steps) + " / " + FormatFixed(m->wall_h, 2)
                      : std::string("—"))
         << " |";
    }
    if (c.evals.empty()) {
      md << " — | — | — | — |" << final_cell(c) << "\n";
      continue;
    }
    const EvalPoint& p = c.evals.back();
    md << " " << FormatFixed(p.asd_m, 1) << " | " << FormatFixed(p.ds, 1) << " | " << FormatFixed(p.off_road_rate, 2) << " | "
       << FormatFixed(p.collision_rate, 2) << " |" << final_cell(c) << "\n";
  }
  // Per config: medians over seeds of the runs that reached each threshold.
  std::map<std::string, std::vector<const RunCurve*>> by_config;
  for (const RunCurve& c : curves) by_config[c.run.config].push_back(&c);
  md << "\nPer config (median over the seeds that reached it; reached/seeds; final eval: the mean over the "
        "seeds that have one):\n\n| config |";
  for (double t : thresholds) md << " episodes to ASD " << FormatFixed(t, 0) << " m |";
  md << " final eval, mean: ASD (m) / OR / collision rate / stuck (seeds) |\n|---|";
  for (size_t i = 0; i < thresholds.size(); ++i) md << "---:|";
  md << "---:|\n";
  for (const auto& [config, runs] : by_config) {
    md << "| " << config << " |";
    for (double t : thresholds) {
      std::vector<double> eps;
      for (const RunCurve* c : runs)
        if (std::optional<Milestone> m = FirstReach(c->evals, t)) eps.push_back(static_cast<double>(m->episodes));
      md << " " << (eps.empty() ? std::string("—") : FormatFixed(Median(eps), 0)) << " (" << eps.size() << "/"
         << runs.size() << ") |";
    }
    double asd = 0.0, off_road = 0.0, collisions = 0.0, stuck = 0.0;
    int finals = 0;
    for (const RunCurve* c : runs)
      if (const std::optional<Summary>& f = c->final_eval) {
        asd += f->avg_safe_distance_m, off_road += f->off_road_rate, collisions += f->collision_rate;
        stuck += f->stuck_rate, ++finals;
      }
    if (finals == 0) {
      md << " — |\n";
    } else {
      md << " " << FormatFixed(asd / finals, 1) << " / " << FormatFixed(off_road / finals, 2) << " / "
         << FormatFixed(collisions / finals, 2) << " / " << FormatFixed(stuck / finals, 2) << " (" << finals << ") |\n";
    }
  }
  // Seed by seed: a config's final evaluations, each rate with its own
  // standard error and the spread over seeds, so that a difference between
  // configs can be read against both.
  if (any_final) {
    md << "\nFinal evaluations seed by seed (each rate ± its standard error over the run's episodes, "
          "sqrt(p (1 - p) / n); over the seeds: mean ± standard deviation):\n\n"
       << "| config | seeds | OR per seed | collision rate per seed | OR over seeds | collision rate over seeds |\n"
       << "|---|---|---|---|---:|---:|\n";
    for (const auto& [config, runs] : by_config) {
      std::string seeds, off_road_cells, collision_cells;
      std::vector<double> off_road, collisions;
      for (const RunCurve* c : runs) {
        const std::optional<Summary>& f = c->final_eval;
        if (!f) continue;
        const std::string sep = off_road.empty() ? "" : ", ";
        seeds += sep + std::to_string(c->run.seed);
        off_road_cells += sep + RateWithError(f->off_road_rate, f->episodes);
        collision_cells += sep + RateWithError(f->collision_rate, f->episodes);
        off_road.push_back(f->off_road_rate);
        collisions.push_back(f->collision_rate);
      }
      if (off_road.empty()) continue;
      md << "| " << config << " | " << seeds << " | " << off_road_cells << " | " << collision_cells << " | "
         << MeanAndSd(off_road) << " | " << MeanAndSd(collisions) << " |\n";
    }
  }
  // Every round: how the episodes of each ended.
  md << "\nEvery evaluation round (episodes: training episodes so far; stuck: ended by standstill or the step limit):\n\n"
     << "| run | env steps | episodes | ASD (m) | OR | collision rate | stuck | destination |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  auto round_row = [&](const RunCurve& c, const std::string& steps, const std::string& episodes, double asd, double off_road,
                       double collisions, double stuck, double destination) {
    md << "| " << c.run.Name() << " | " << steps << " | " << episodes << " | " << FormatFixed(asd, 1) << " | "
       << FormatFixed(off_road, 2) << " | " << FormatFixed(collisions, 2) << " | " << FormatShare(stuck) << " | "
       << FormatShare(destination) << " |\n";
  };
  for (const RunCurve& c : curves) {
    for (const EvalPoint& p : c.evals)
      round_row(c, std::to_string(p.env_steps), std::to_string(p.episodes), p.asd_m, p.off_road_rate, p.collision_rate,
                p.stuck_rate, p.destination_rate);
    if (const std::optional<Summary>& f = c.final_eval)
      round_row(c, "final", std::to_string(f->episodes) + " eval", f->avg_safe_distance_m, f->off_road_rate,
                f->collision_rate, f->stuck_rate, f->destination_rate);
    if (const std::optional<Summary>& f = c.final_eval_best)
      round_row(c, "final, best" + (c.best_env_steps ? " (" + std::to_string(*c.best_env_steps) + ")" : std::string()),
                std::to_string(f->episodes) + " eval", f->avg_safe_distance_m, f->off_road_rate, f->collision_rate,
                f->stuck_rate, f->destination_rate);
  }
  return md.str();
}

void WriteStudyReport(const std::string& dir, const std::vector<RunCurve>& curves,
                      const std::vector<double>& thresholds) {
  CreateDirectories(dir, "the study report");
  WriteFileAtomically(dir + "/study.json", StudyToJson(curves, thresholds).dump(2) + "\n");
  WriteFileAtomically(dir + "/study.md", StudyMarkdown(curves, thresholds));
  LineChart asd{.title = "evaluation: average safe distance", .x_label = "environment steps", .y_label = "ASD (m)"};
  LineChart ds{.title = "evaluation: driving score", .x_label = "environment steps", .y_label = "DS (ER x AR)"};
  asd.y_marks = thresholds;
  for (const RunCurve& c : curves) {
    LineSeries a{c.run.Name(), {}}, d{c.run.Name(), {}};
    for (const EvalPoint& p : c.evals) {
      a.points.push_back({static_cast<double>(p.env_steps), p.asd_m});
      d.points.push_back({static_cast<double>(p.env_steps), p.ds});
    }
    asd.series.push_back(a);
    ds.series.push_back(d);
  }
  cv::Mat both;
  cv::vconcat(DrawLineChart(asd), DrawLineChart(ds), both);
  const std::string png = dir + "/study.png", tmp = dir + "/study.tmp.png";
  if (!cv::imwrite(tmp, both)) throw IoError(tmp, "a writable PNG file");
  fs::rename(tmp, png);
}

}  // namespace egads
