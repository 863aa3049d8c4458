// Demonstrations end to end on real SUMO networks: record expert drives as
// FCD, convert them (and an FCD written by plain sumo) into a dataset, read
// it with h5py, replay the fitted actions, compare the rendered observations
// with the environment's own, and refuse bad FCD without leaving a file.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "egads/common/error.h"
#include "egads/common/seed.h"
#include "egads/demo/action_fit.h"
#include "egads/demo/convert.h"
#include "egads/demo/dataset.h"
#include "egads/demo/fcd_reader.h"
#include "egads/demo/record.h"

namespace fs = std::filesystem;
using namespace egads;
using namespace egads::demo;

namespace {

std::string Source(const std::string& rel) { return std::string(EGADS_SOURCE_DIR) + "/" + rel; }

std::string FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("egads_demo_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

EnvOptions Town03() {
  EnvOptions env;
  env.net_file = Source("networks/town03/town03.net.xml");
  env.routes_file = Source("routes/town03.rou.xml");
  env.traffic.vehicles = 40;
  env.obs.image_size_px = 64;
  return env;
}

std::vector<RecordedEpisode> Record(const std::string& dir, int episodes) {
  RecordOptions r;
  r.env = Town03();
  r.episodes = episodes;
  r.out_dir = dir;
  return RecordDemos(r);
}

ConvertOptions ConvertFrom(const std::string& rec_dir, const std::string& out) {
  ConvertOptions c;
  c.env = Town03();
  c.env.obs.types = {"birdeye", "lidar"};
  c.sources = SourcesFromRecordDir(rec_dir);
  c.out = out;
  return c;
}

// The ego's box-centre states in an FCD file, read independently of the
// converter.
std::vector<VehicleState> EgoTrack(const std::string& fcd, const std::string& id, double length_m, double t0,
                                   double t1) {
  FcdReader reader(fcd);
  FcdTimestep step;
  std::vector<VehicleState> track;
  while (reader.Next(&step)) {
    if (step.time_s < t0 - 1e-6 || step.time_s > t1 + 1e-6) continue;
    for (const FcdVehicle& v : step.vehicles)
      if (v.id == id) {
        VehicleState s;
        s.yaw_rad = YawFromSumoAngle(v.angle_deg);
        s.center_m = Eigen::Vector2d(v.x, v.y) - 0.5 * length_m * s.Heading();
        s.speed_mps = v.speed_mps;
        track.push_back(s);
      }
  }
  return track;
}

int RunPython(const std::string& script) {
  const std::string path = (fs::temp_directory_path() / ("egads_h5_" + std::to_string(getpid()) + ".py")).string();
  std::ofstream(path) << script;
  const int rc = std::system(("/usr/bin/python3 " + path).c_str());
  fs::remove(path);
  return rc;
}

}  // namespace

TEST_CASE("demo: record 2 expert episodes, convert, read with h5py, replay the fitted actions") {
  const std::string dir = FreshDir("roundtrip");
  std::vector<RecordedEpisode> recorded = Record(dir + "/rec", 2);
  REQUIRE(recorded.size() == 2);
  for (const RecordedEpisode& e : recorded) {
    CHECK(fs::exists(e.fcd_path));
    CHECK_FALSE(fs::exists(e.fcd_path + ".tmp"));
    CHECK(e.manifest["ego_id"] == "ego");
    CHECK(e.manifest["route_edges"].size() >= 2);
  }
  // SUMO's own Python tools read the FCD.
  REQUIRE(RunPython("import sys\nsys.path.append('/usr/share/sumo/tools')\nimport sumolib\n"
                    "n = sum(1 for _ in sumolib.xml.parse_fast('" + recorded[0].fcd_path +
                    "', 'vehicle', ['id', 'x', 'y']))\nsys.exit(0 if n > 100 else 1)\n") == 0);

  const std::string out = dir + "/demos.h5";
  ConvertStats stats = ConvertFcd(ConvertFrom(dir + "/rec", out));
  REQUIRE(stats.episodes == 2);
  REQUIRE(fs::exists(out));

  // The layout as h5py sees it: N+1 observations, N actions and flags.
  const std::string check =
      "import sys, h5py, numpy as np\n"
      "f = h5py.File('" + out + "', 'r')\n"
      "assert f.attrs['total_episodes'] == 2, f.attrs['total_episodes']\n"
      "for i in range(2):\n"
      "  e = f['episode_%d' % i]\n"
      "  n = e['actions'].shape[0]\n"
      "  assert e['actions'].shape == (n, 2) and e['actions'].dtype == np.float32\n"
      "  assert np.all(np.abs(e['actions'][:]) <= 1)\n"
      "  for t, c in (('birdeye', 3), ('lidar', 3)):\n"
      "    o = e['observations/' + t]\n"
      "    assert o.shape == (n + 1, 64, 64, c) and o.dtype == np.uint8, (t, o.shape, o.dtype)\n"
      "  for k in ('rewards', 'terminations', 'truncations', 'infos/f1', 'infos/f2', 'infos/r_sc',\n"
      "            'infos/front_ttc_s', 'infos/lateral_offset_m', 'infos/fit_x_m'):\n"
      "    assert e[k].shape == (n,), k\n"
      "  assert e['terminations'][-1] == 1 and e['terminations'][:-1].sum() == 0\n"
      "  assert e.attrs['ego_id'] in ('ego', b'ego')\n"
      "  assert 0 <= e.attrs['fit_rms_position_m'] < 1\n";
  REQUIRE(RunPython(check) == 0);

  // The fitted actions, driven through our bicycle model from the first FCD
  // state, reproduce the FCD trajectory.
  EgoOptions ego;
  for (int i = 0; i < 2; ++i) {
    DemoEpisode e = ReadDemoEpisode(out, i);
    const nlohmann::json& m = recorded[static_cast<size_t>(i)].manifest;
    std::vector<VehicleState> track = EgoTrack(recorded[static_cast<size_t>(i)].fcd_path, "ego", ego.length_m,
                                               m["start_time_s"], m["end_time_s"]);
    REQUIRE(static_cast<int>(track.size()) >= e.steps() + 1);
    std::vector<Eigen::Vector2d> actions;
    for (int k = 0; k < e.steps(); ++k) actions.emplace_back(e.actions[2 * k], e.actions[2 * k + 1]);
    std::vector<VehicleState> replay = ReplayActions(track[0], actions, ego);
    double sq = 0, worst = 0;
    for (int k = 0; k <= e.steps(); ++k) {
      const double d = (replay[k].center_m - track[k].center_m).norm();
      sq += d * d;
      worst = std::max(worst, d);
    }
    const double rms = std::sqrt(sq / (e.steps() + 1));
    INFO("episode " << i << ": " << e.steps() << " steps, replay RMS " << rms << " m, max " << worst << " m");
    CHECK(rms <= 0.10);
    CHECK(worst <= 1.0);
    CHECK(std::abs(rms - e.fit_rms_position_m) < 1e-3);
  }
  fs::remove_all(dir);
}

TEST_CASE("demo: the observation rendered from FCD is the environment's own, pixel for pixel") {
  const std::string dir = FreshDir("obs");
  Record(dir + "/rec", 1);
  const std::string out = dir + "/demos.h5";
  ConvertOptions c = ConvertFrom(dir + "/rec", out);
  c.env.obs.types = {"birdeye"};
  ConvertFcd(c);
  DemoEpisode demo = ReadDemoEpisode(out, 0);

  // The same episode again, the environment rendering its own frames.
  EnvOptions env_options = Town03();
  env_options.control = EgoControl::kSumoExpert;
  env_options.obs.types = {"birdeye"};
  DrivingEnv env(env_options);
  std::vector<cv::Mat> frames;
  frames.push_back(env.Reset(MixSeed(env_options.seed)).Get("birdeye").clone());
  for (int k = 0; k < demo.steps(); ++k) frames.push_back(env.Step(0, 0).obs->Get("birdeye").clone());

  const size_t frame_bytes = 64 * 64 * 3;
  const auto& bytes = demo.observations.at("birdeye");
  long long differing = 0, total = 0;
  for (int k = 0; k <= demo.steps(); ++k) {
    const uint8_t* ours = bytes.data() + k * frame_bytes;
    for (size_t p = 0; p < frame_bytes; ++p) differing += ours[p] != frames[static_cast<size_t>(k)].data[p];
    total += static_cast<long long>(frame_bytes);
  }
  INFO(differing << " of " << total << " bytes differ over " << demo.steps() + 1 << " frames");
  // Measured: identical. FCD positions carry 6 decimals, so a
  // sub-micrometre difference could in principle move a polygon edge across
  // a pixel centre; a handful of bytes is the most that may ever differ.
  CHECK(differing <= total / 100000);
  fs::remove_all(dir);
}

TEST_CASE("demo: an FCD written by plain sumo (netgenerate + randomTrips.py) converts, ego picked by id") {
  const std::string dir = FreshDir("plain");
  const std::string net = dir + "/grid.net.xml", trips = dir + "/trips.xml", fcd = dir + "/fcd.xml";
  REQUIRE(std::system(("netgenerate --grid --grid.number 4 --grid.length 120 --default.lanenumber 2 "
                       "--default.junctions.radius 12 --output-file " + net + " > /dev/null 2>&1").c_str()) == 0);
  REQUIRE(std::system(("/usr/bin/python3 /usr/share/sumo/tools/randomTrips.py -n " + net + " -o " + trips +
                       " -e 40 -p 2 --seed 3 --min-distance 300 > /dev/null 2>&1").c_str()) == 0);
  REQUIRE(std::system(("sumo -n " + net + " -r " + trips + " --step-length 0.1 --end 120 --fcd-output " + fcd +
                       " --no-step-log --no-warnings > /dev/null 2>&1").c_str()) == 0);
  ConvertOptions c;
  c.env = Town03();
  c.env.net_file = net;
  c.env.routes_file.clear();
  c.env.obs.types = {"birdeye"};
  c.env.termination.max_steps = 2000;
  c.sources = {{.fcd = fcd, .ego_ids = {"2", "5"}}};
  c.out = dir + "/plain.h5";
  ConvertStats s = ConvertFcd(c);
  INFO("worst fit RMS " << s.worst_rms_position_m << " m, max " << s.worst_max_position_m << " m; "
                          << s.split_jumps << " jumps split at, " << s.cut_episodes << " cut");
  // SUMO's default cars change lanes in one step (the trajectory is split
  // there) and brake at up to 4.5 m/s^2, beyond the bicycle's 3.
  REQUIRE(s.episodes >= 2);
  CHECK(s.steps > 200);
  CHECK(s.worst_rms_position_m < 1.0);
  CHECK(s.worst_max_position_m <= c.max_fit_error_m);
  DemoEpisode e = ReadDemoEpisode(c.out, 0);
  CHECK((e.ego_id == "2" || e.ego_id == "5"));
  CHECK(e.observations.at("birdeye").size() == static_cast<size_t>(e.steps() + 1) * 64 * 64 * 3);

  // A period other than the agent's 0.1 s step is refused, naming the file.
  const std::string coarse = dir + "/coarse.xml";
  REQUIRE(std::system(("sumo -n " + net + " -r " + trips + " --step-length 1 --end 60 --fcd-output " + coarse +
                       " --no-step-log --no-warnings > /dev/null 2>&1").c_str()) == 0);
  c.sources = {{.fcd = coarse, .ego_ids = {"2"}}};
  c.out = dir + "/coarse.h5";
  REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains(coarse) && Catch::Contains("--step-length 0.1"));
  CHECK_FALSE(fs::exists(c.out));
  // FCD holds no traffic light states: drawing the lights is refused.
  c.sources = {{.fcd = fcd, .ego_ids = {"2"}}};
  c.env.obs.traffic_lights = 1;
  REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains("env.traffic_lights"));
  CHECK_FALSE(fs::exists(c.out));
  fs::remove_all(dir);
}

TEST_CASE("demo: bad FCD names the file and line and leaves no dataset") {
  const std::string dir = FreshDir("bad");
  std::vector<RecordedEpisode> rec = Record(dir + "/rec", 1);
  std::stringstream buf;
  buf << std::ifstream(rec[0].fcd_path).rdbuf();
  const std::string text = buf.str();
  ConvertOptions c = ConvertFrom(dir + "/rec", dir + "/out.h5");
  c.env.obs.types = {"birdeye"};
  auto convert_text = [&](const std::string& body, const std::vector<std::string>& egos = {"ego"}) {
    const std::string path = dir + "/bad.fcd.xml";
    std::ofstream(path) << body;
    c.sources = {{.fcd = path, .ego_ids = egos}};
    return path;
  };
  SECTION("truncated") {
    const std::string path = convert_text(text.substr(0, text.size() / 2));
    REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains(path) && Catch::Contains("truncated"));
  }
  SECTION("a missing attribute") {
    std::string body = text;
    const size_t at = body.find(" speed=\"", body.find("<vehicle"));
    body.erase(at, body.find('"', at + 8) + 1 - at);
    const std::string path = convert_text(body);
    REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains(path + ":") && Catch::Contains("'speed'"));
  }
  SECTION("an unknown ego id") {
    const std::string path = convert_text(text, {"nobody"});
    REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains(path) && Catch::Contains("'nobody'"));
  }
  SECTION("not FCD at all") {
    const std::string path = convert_text("<routes><vehicle id=\"a\"/></routes>");
    REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains(path + ":1") && Catch::Contains("fcd-export"));
  }
  SECTION("vehicles off the net (another network's FCD)") {
    convert_text(text);
    c.env.net_file = Source("networks/town06/town06.net.xml");
    c.env.routes_file.clear();
    REQUIRE_THROWS_WITH(ConvertFcd(c), Catch::Contains("town06") && Catch::Contains("vehicle 'ego'"));
  }
  CHECK_FALSE(fs::exists(c.out));
  CHECK_FALSE(fs::exists(c.out + ".tmp"));
  fs::remove_all(dir);
}

TEST_CASE("demo: the FCD reader streams timesteps and skips persons") {
  const std::string dir = FreshDir("reader");
  const std::string path = dir + "/small.xml";
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<fcd-export>\n"
                         "  <timestep time=\"0.00\">\n    <vehicle id=\"a&amp;b\" x=\"1.5\" y=\"2\" angle=\"90\" "
                         "type=\"car\" speed=\"3\" lane=\"e1_0\"/>\n    <person id=\"p\" x=\"0\" y=\"0\"/>\n"
                         "  </timestep>\n  <timestep time=\"0.10\"/>\n</fcd-export>\n";
  FcdReader reader(path);
  FcdTimestep step;
  REQUIRE(reader.Next(&step));
  REQUIRE(step.vehicles.size() == 1);
  CHECK(step.vehicles[0].id == "a&b");
  CHECK(step.vehicles[0].x == 1.5);
  CHECK(step.vehicles[0].lane == "e1_0");
  CHECK(step.vehicles[0].line == 5);
  REQUIRE(reader.Next(&step));
  CHECK(step.time_s == Approx(0.1));
  CHECK(step.vehicles.empty());
  CHECK_FALSE(reader.Next(&step));
  CHECK_THROWS_WITH(FcdReader(dir + "/missing.xml"), Catch::Contains("missing.xml"));
  fs::remove_all(dir);
}
