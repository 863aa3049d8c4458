// The `egads` binary as a user runs it: exit codes, --help, JSON output.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <array>
#include <sstream>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace {

struct RunResult {
  int exit_code;
  std::string out;  // stdout and stderr together
};

// A shell command's exit code and output (what it writes to stdout; append
// 2>&1 for stderr too).
RunResult RunCommand(const std::string& cmd) {
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

// `wrapper` runs before the binary, e.g. "xvfb-run -a".
RunResult RunEgads(const std::string& args, bool stdout_only = false, const std::string& wrapper = "") {
  return RunCommand(wrapper + (wrapper.empty() ? "" : " ") + std::string(EGADS_BINARY_DIR) + "/egads " + args +
                    (stdout_only ? " 2>/dev/null" : " 2>&1"));
}

// The codec (FourCC) and the frame count of a video file, as OpenCV reads it.
std::pair<std::string, int> VideoCodecAndFrames(const std::string& path) {
  cv::VideoCapture video(path);
  if (!video.isOpened()) return {"", 0};
  const int fourcc = static_cast<int>(video.get(cv::CAP_PROP_FOURCC));
  std::string codec;
  for (int i = 0; i < 4; ++i) codec += static_cast<char>((fourcc >> (8 * i)) & 0xff);
  int frames = 0;
  for (cv::Mat m; video.read(m);) ++frames;
  return {codec, frames};
}

std::string Town(const std::string& t) { return std::string(EGADS_SOURCE_DIR) + "/networks/" + t + "/" + t + ".net.xml"; }

}  // namespace

TEST_CASE("cli: --help works for the binary and for drive") {
  RunResult top = RunEgads("--help");
  CHECK(top.exit_code == 0);
  CHECK_THAT(top.out, Catch::Contains("drive"));
  RunResult version = RunEgads("--version");
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.out, Catch::StartsWith("egads 0."));
  RunResult drive = RunEgads("drive --help");
  CHECK(drive.exit_code == 0);
  CHECK_THAT(drive.out, Catch::Contains("--policy") && Catch::Contains("--mode") && Catch::Contains("--json"));
}

TEST_CASE("cli: drive --json prints episodes and the summary") {
  RunResult r = RunEgads("drive --net " + Town("town03") + " --episodes 2 --seed 4 --json", true);
  REQUIRE(r.exit_code == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j["episodes"].size() == 2);
  for (const char* key : {"OR", "ER", "ASD", "AR", "DS", "route_completion", "collision_rate"})
    CHECK(j["summary"].contains(key));
  CHECK(j["episodes"][0].contains("return_f1"));
  CHECK(j["summary"]["collision_rate"] == 0.0);
}

TEST_CASE("cli: drive --set env.key=value changes the environment as a config would") {
  RunResult r = RunEgads("drive --net " + Town("town03") + " --episodes 1 --policy random --set env.max_steps=7 --json", true);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["episodes"][0]["steps"].get<int>() <= 7);
  RunResult bad = RunEgads("drive --net " + Town("town03") + " --set env.history=0");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Catch::Contains("env.history") && Catch::Contains("[1, 32]"));
  // A route range the network cannot give names the keys and the flag that fixes it.
  RunResult far = RunEgads("drive --net " + Town("town03") + " --set env.min_route_m=20000 --set env.max_route_m=30000");
  CHECK(far.exit_code == 2);
  CHECK_THAT(far.out, Catch::Contains("env.min_route_m") && Catch::Contains("--set env.min_route_m="));
}

TEST_CASE("cli: drive --steps-csv writes one row per step, with its reward terms and TTCs") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data";
  std::filesystem::create_directories(dir);
  const std::string csv = dir + "/drive_steps.csv";
  std::filesystem::remove(csv);
  RunResult r = RunEgads("drive --net " + Town("town03") + " --episodes 2 --seed 4 --set env.front_ttc=route --steps-csv " +
                             csv + " --json",
                         true);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::ifstream in(csv);
  std::string header, line, last;
  REQUIRE(std::getline(in, header));
  for (const char* column : {"episode", "turn_ahead_deg", "front_ttc_s", "front_vehicle", "collision_vehicle",
                             "collision_bearing_deg", "r_ft", "r_lt", "f2", "termination"})
    CHECK_THAT(header, Catch::Contains(column));
  int rows = 0, ended = 0;
  double f2_sum = 0.0;
  // The index of a column that is not the first.
  const auto column = [&](const std::string& name) {
    int k = 0;
    for (size_t at = 0; at < header.find("," + name + ","); at = header.find(',', at + 1)) ++k;
    return k;
  };
  const int f2_column = column("f2"), collision_column = column("collision_vehicle");
  while (std::getline(in, line)) {
    ++rows;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (line.back() != ',') ++ended;  // the termination column is filled on an episode's last step only
    // The collision columns are filled on a collision's step only.
    const bool collided = line.size() >= 10 && line.compare(line.size() - 10, 10, ",collision") == 0;
    CHECK(cells.at(collision_column).empty() == !collided);
    if (cells.at(0) == "1") f2_sum += std::stod(cells.at(f2_column));
  }
  CHECK(rows == j["episodes"][0]["steps"].get<int>() + j["episodes"][1]["steps"].get<int>());
  CHECK(ended == 2);
  CHECK(f2_sum == Approx(j["episodes"][0]["return_f2"].get<double>()).epsilon(1e-4));

  RunResult bad = RunEgads("drive --net " + Town("town03") + " --set env.front_ttc=curved");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Catch::Contains("env.front_ttc") && Catch::Contains("straight, route, route_yield or route_leader"));
  RunResult unwritable = RunEgads("drive --net " + Town("town03") + " --episodes 1 --steps-csv /nonexistent/dir/s.csv");
  CHECK(unwritable.exit_code == 2);
  CHECK_THAT(unwritable.out, Catch::Contains("/nonexistent/dir/s.csv"));
}

TEST_CASE("cli: bad input gets a clear error and exit code 2") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data";
  std::filesystem::create_directories(dir);
  const std::string malformed = dir + "/cli_malformed.net.xml";
  std::ofstream(malformed) << "<net><edge id=\"a\"><lane id=\"a_0\" shape=\"0,0 ten,0\"/></edge></net>";
  const std::string bad_routes = dir + "/cli_bad.rou.xml";
  std::ofstream(bad_routes) << "<routes><route id=\"ego_random_0\" edges=\"no_such_edge\"/></routes>";
  const std::string bad_trip = dir + "/cli_bad_trip.rou.xml";
  std::ofstream(bad_trip) << "<routes><trip id=\"t0\" depart=\"0\" from=\"no_such_edge\" to=\"gone\"/></routes>";
  const std::string bad_vtype = dir + "/cli_bad_vtype.rou.xml";
  std::ofstream(bad_vtype) << "<routes><vehicle id=\"v0\" depart=\"0\" type=\"ghost_type\"><route edges=\"a b\"/>"
                              "</vehicle></routes>";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"drive --net /no/such/file.net.xml", "/no/such/file.net.xml"},
      {"drive --net " + malformed, "ten"},
      {"drive --net " + Town("town03") + " --routes " + bad_routes, "no_such_edge"},
      {"drive --net " + Town("town03") + " --mode loop", "loop"},
      {"drive --net " + Town("town03") + " --policy genius", "genius"},
      {"drive --net " + Town("town03") + " --seed banana", "banana"},
      {"drive --net " + Town("town05") + " --mode roundabout", "roundabout"},
      {"drive --net " + Town("town03") + " --episodes 0", "--episodes"},
      {"drive", "--net"},
      {"fly", "fly"},
      {"study --out " + dir + "/s --seeds 1,x", "--seeds"},
      {"study --out " + dir + "/s --configs /no/such.json", "/no/such.json"},
      {"probe --checkpoint /no/such/run", "/no/such/run"},
      {"probe --checkpoint /no/such/run --termination never", "--termination"},
      {"train --net " + Town("town03") + " --out /proc/egads_no_run", "/proc/egads_no_run"},
      {"train --net " + Town("town03") + " --seed -1 --out " + dir + "/never", "--seed"},
      {"train --net " + Town("town03") + " --steps 0 --out " + dir + "/never", "--steps"},  // not "the config's total"
      {"train --net " + Town("town03") + " --set env.image_size=1e400 --out " + dir + "/never", "env.image_size"},
      {"bench gemm --threads -3", "--threads"},
      {"drive --net " + Town("town03") + " --seed 3x", "--seed"},
      {"drive --net " + Town("town03") + " --routes " + bad_trip + " --episodes 1", "cli_bad_trip.rou.xml"},
      {"drive --net " + Town("town03") + " --routes " + bad_vtype + " --episodes 1", "cli_bad_vtype.rou.xml"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    RunResult r = RunEgads(c.args);
    INFO(r.out);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out, Catch::Contains(c.expect));
  }
}

TEST_CASE("cli: render writes PNG frames and an H.264 video per type on a network it has never seen") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/cli_render";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string net = dir + "/rand.net.xml";
  REQUIRE(std::system(("netgenerate --rand --rand.iterations 60 --seed 5 --output-file " + net + " > /dev/null 2>&1").c_str()) == 0);
  RunResult r = RunEgads("render --net " + net + " --steps 12 --episodes 3 --image-size 64 --vehicles 20 --video-size 256 --out " +
                         dir + "/out");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  for (const char* type : {"birdeye", "lidar", "lidar_noground", "semantic"}) {
    INFO(type);
    CHECK(std::filesystem::exists(dir + "/out/" + type + "/ep00_0000.png"));
    const auto [codec, frames] = VideoCodecAndFrames(dir + "/out/" + type + ".mp4");
    CHECK(codec == "avc1");
    CHECK(frames == 12);
    CHECK_FALSE(std::filesystem::exists(dir + "/out/" + type + ".tmp.mp4"));
  }
  RunResult bad = RunEgads("render --net " + net + " --obs radar --out " + dir + "/bad");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Catch::Contains("--obs") && Catch::Contains("radar") && Catch::Contains("birdeye"));
}

TEST_CASE("cli: --sumocfg brings a whole scenario (bus stops, a vType distribution), --additional the stops alone") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/cli_scenario";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/scenario");
  REQUIRE(std::system(("netgenerate --grid --grid.number 3 --grid.length 100 --default.lanenumber 2 --output-file " + dir +
                       "/scenario/grid.net.xml > /dev/null 2>&1").c_str()) == 0);
  std::ofstream(dir + "/scenario/stops.add.xml")
      << "<additional><busStop id=\"bs1\" lane=\"A0A1_0\" startPos=\"20\" endPos=\"45\"/>"
         "<busStop id=\"bs2\" lane=\"A1A2_0\" startPos=\"20\" endPos=\"45\"/></additional>\n";
  std::ofstream(dir + "/scenario/bus.rou.xml")
      << "<routes>\n"
         "  <vTypeDistribution id=\"mix\">\n"
         "    <vType id=\"small\" length=\"4\" probability=\"0.7\"/>\n"
         "    <vType id=\"van\" length=\"6\" vClass=\"delivery\" probability=\"0.3\"/>\n"
         "  </vTypeDistribution>\n"
         "  <vType id=\"bus\" vClass=\"bus\" length=\"12\"/>\n"
         // Routed by its stops alone, as SUMO's DRT scenario does.
         "  <trip id=\"bus0\" type=\"bus\" depart=\"0\"><stop busStop=\"bs1\" duration=\"20\"/><stop busStop=\"bs2\" duration=\"20\"/></trip>\n"
         "  <flow id=\"cars\" type=\"mix\" begin=\"0\" end=\"100\" number=\"20\" from=\"A1A0\" to=\"B0C0\"/>\n"
         "</routes>\n";
  // Paths in the .sumocfg are relative to it.
  std::ofstream(dir + "/city.sumocfg")
      << "<configuration><input><net-file value=\"scenario/grid.net.xml\"/>"
         "<route-files value=\"scenario/bus.rou.xml\"/><additional-files value=\"scenario/stops.add.xml\"/>"
         "</input><time><step-length value=\"0.5\"/></time></configuration>\n";
  RunResult whole = RunEgads("drive --sumocfg " + dir + "/city.sumocfg --episodes 1 --vehicles 5 --max-steps 60 --json", true);
  INFO(whole.out);
  REQUIRE(whole.exit_code == 0);
  CHECK(nlohmann::json::parse(whole.out)["net"] == dir + "/scenario/grid.net.xml");
  // The routes alone stop at a bus stop SUMO does not know: exit 2 naming the file.
  RunResult alone = RunEgads("drive --net " + dir + "/scenario/grid.net.xml --routes " + dir + "/scenario/bus.rou.xml --episodes 1 --max-steps 20");
  INFO(alone.out);
  CHECK(alone.exit_code == 2);
  CHECK_THAT(alone.out, Catch::Contains("bus.rou.xml") && Catch::Contains("bs1"));
  RunResult with_stops = RunEgads("render --net " + dir + "/scenario/grid.net.xml --routes " + dir + "/scenario/bus.rou.xml --additional " +
                                  dir + "/scenario/stops.add.xml --obs birdeye --image-size 64 --steps 5 --no-png --out " + dir + "/render");
  INFO(with_stops.out);
  CHECK(with_stops.exit_code == 0);
  // Bad scenario input is named.
  std::ofstream(dir + "/no_net.sumocfg") << "<configuration><input/></configuration>\n";
  RunResult no_net = RunEgads("drive --sumocfg " + dir + "/no_net.sumocfg");
  CHECK(no_net.exit_code == 2);
  CHECK_THAT(no_net.out, Catch::Contains("no_net.sumocfg") && Catch::Contains("net-file"));
  RunResult both = RunEgads("drive --sumocfg " + dir + "/city.sumocfg --net " + dir + "/scenario/grid.net.xml");
  CHECK(both.exit_code == 2);
  CHECK_THAT(both.out, Catch::Contains("--sumocfg"));
  CHECK(RunEgads("drive --net " + dir + "/scenario/grid.net.xml --additional " + dir + "/missing.add.xml").exit_code == 2);
}

TEST_CASE("cli: bench env --json reports env and SUMO-only rates and the breakdown") {
  RunResult r = RunEgads("bench env --net " + Town("town05") + " --vehicles 30 --steps 200 --obs birdeye --image-size 64 --json", true);
  REQUIRE(r.exit_code == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["env_steps_per_s"].get<double>() > 0);
  CHECK(j["sumo_only_steps_per_s"].get<double>() > 0);
  for (const char* key : {"sim", "query", "raster", "safety"}) CHECK(j["breakdown_ms"].contains(key));
  CHECK(j["breakdown_ms"]["raster"].get<double>() > 0);
  // The env flags of drive: --set (here a 20-step episode limit, so the 200 steps span several episodes).
  RunResult short_episodes =
      RunEgads("bench env --net " + Town("town05") + " --vehicles 10 --steps 200 --obs none --set env.max_steps=20 --json", true);
  REQUIRE(short_episodes.exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(short_episodes.out);
  CHECK(s["episode_steps_max"] == 20);
  CHECK(s["episodes"].get<int>() >= 10);
  CHECK(RunEgads("bench env --obs none").exit_code == 2);  // no --net, no --sumocfg
}

TEST_CASE("cli: train, then eval --json, imagine and report on the run directory") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/cli_train";
  std::filesystem::remove_all(dir);
  const std::string tiny =
      " --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4"
      " --set agent.flow_steps=1 --set agent.flow_hidden=8 --set agent.horizon=3 --set agent.actor_units=16"
      " --set agent.value_units=16 --set agent.reward_units=16 --set agent.batch=2 --set agent.chunk=4"
      " --set env.vehicles=20 --set train.prefill_steps=100 --set train.train_every=50 --set train.train_iters=2"
      " --set train.eval_every=200 --set train.eval_episodes=1 --set train.checkpoint_every=200"
      " --set agent.actor_ema=0.2";
  RunResult train = RunEgads("train --net " + Town("town05") + " --config " + std::string(EGADS_SOURCE_DIR) +
                             "/configs/smoke.json --steps 200 --quiet --out " + dir + tiny);
  INFO(train.out);
  REQUIRE(train.exit_code == 0);
  RunResult eval = RunEgads("eval --checkpoint " + dir + " --nets " + Town("town03") + "," + Town("town06") +
                                " --episodes 1 --json",
                            true);
  INFO(eval.out);
  REQUIRE(eval.exit_code == 0);
  nlohmann::json j = nlohmann::json::parse(eval.out);
  CHECK(j.contains(Town("town03")));  // keyed by the path as given
  CHECK(j.contains(Town("town06")));
  CHECK(j[Town("town03")]["name"] == "town03");
  CHECK(j[Town("town03")]["summary"].contains("DS"));
  CHECK(j[Town("town03")]["summary"].contains("AR_train"));
  CHECK(j[Town("town06")]["episodes"].size() == 1);
  // A bad network keeps the good one's results, then fails naming the bad file.
  const std::string broken = dir + "/broken.net.xml";
  std::ofstream(broken) << "<net><edge id=\"a\"><lane id=\"a_0\" shape=\"0,0 ten,0\"/></edge></net>";
  RunResult mixed = RunEgads("eval --checkpoint " + dir + " --nets " + Town("town05") + "," + broken + " --episodes 1");
  INFO(mixed.out);
  CHECK(mixed.exit_code == 2);
  CHECK_THAT(mixed.out, Catch::Contains("| town05 |") && Catch::Contains("broken.net.xml"));
  RunResult imagine = RunEgads("imagine --run " + dir + " --context 4 --horizon 6 --out " + dir + "/im.png");
  INFO(imagine.out);
  CHECK(imagine.exit_code == 0);
  // Three labelled rows (context, real, imagined) of (size + 2 px border) tiles, the shorter context row padded.
  const cv::Mat grid = cv::imread(dir + "/im.png");
  REQUIRE_FALSE(grid.empty());
  CHECK(grid.rows % 3 == 0);
  CHECK(grid.cols == 96 + 6 * (grid.rows / 3));
  RunResult probe = RunEgads("probe --checkpoint " + dir + " --states 1 --horizon 3 --prefix follower --prefix-min 3 --prefix-max 8 --json",
                              true);
  INFO(probe.out);
  REQUIRE(probe.exit_code == 0);
  CHECK(nlohmann::json::parse(probe.out)["plans"].size() == 6);  // straight, left, right, brake, follower, policy
  RunResult corners = RunEgads("probe --checkpoint " + dir + " --states 1 --horizon 3 --prefix follower --at corners --json", true);
  INFO(corners.out);
  REQUIRE(corners.exit_code == 0);
  CHECK(nlohmann::json::parse(corners.out)["plans"][4]["name"] == "follower");
  RunResult open_loop = RunEgads("probe --run " + dir + " --open-loop --prefix follower --episodes 1 --horizon 3 --json", true);
  INFO(open_loop.out);
  REQUIRE(open_loop.exit_code == 0);
  const nlohmann::json ol = nlohmann::json::parse(open_loop.out);
  CHECK(ol["horizon"] == 3);
  CHECK(ol["driver"] == "follower");
  CHECK(ol["corners"]["starts"].get<int>() + ol["elsewhere"]["starts"].get<int>() > 0);
  CHECK(ol["elsewhere"]["abs_error"].size() == 3);
  CHECK(RunEgads("probe --run " + dir + " --open-loop --at corners").exit_code == 2);
  RunResult features = RunEgads("probe --run " + dir + " --features --episodes 3 --json", true);
  INFO(features.out);
  REQUIRE(features.exit_code == 0);
  const nlohmann::json fj = nlohmann::json::parse(features.out)["features"];
  REQUIRE(fj.size() == 4);
  CHECK(fj[0]["test_steps"].get<int>() > 0);
  CHECK(fj[2]["r2"].get<double>() <= 1.0);
  CHECK(fj[3]["target"].get<std::string>().find("steer") != std::string::npos);
  // At the follower's turns, the policy's steer against the follower's (both |a| <= 1).
  const nlohmann::json turns = nlohmann::json::parse(features.out)["turns"];
  CHECK(turns["steps"].get<int>() >= 0);
  CHECK(turns["follower_abs_steer"].get<double>() <= 1.0);
  CHECK(turns["policy_abs_steer"].get<double>() <= 1.0);
  CHECK(turns["abs_steer_error"].get<double>() <= 2.0);
  CHECK(std::abs(turns["policy_toward"].get<double>()) <= 1.0);
  CHECK(std::abs(turns["steer_correlation"].get<double>()) <= 1.0);
  CHECK(RunEgads("probe --run " + dir + " --features --episodes 2").exit_code == 2);
  CHECK(RunEgads("probe --run " + dir + " --features --at corners").exit_code == 2);
  CHECK(RunEgads("probe --checkpoint " + dir + " --at bends").exit_code == 2);
  CHECK(RunEgads("probe --checkpoint " + dir + " --prefix nobody").exit_code == 2);
  // --net repeats, --set overrides env keys of the run's config, --threads the agent's.
  RunResult repeated = RunEgads("eval --run " + dir + " --net " + Town("town03") + " --net " + Town("town06") +
                                    " --episodes 1 --set env.vehicles=10 env.max_steps=40 --threads 1 --json"
                                    " --steps-csv " + dir + "/steps",
                                true);
  INFO(repeated.out);
  REQUIRE(repeated.exit_code == 0);
  nlohmann::json rj = nlohmann::json::parse(repeated.out);
  CHECK(rj.size() == 2);
  CHECK(rj[Town("town06")]["episodes"][0]["steps"].get<int>() <= 40);
  // --steps-csv: one file per network, a header and a row per step driven.
  for (const char* town : {"town03", "town06"}) {
    std::ifstream csv(dir + "/steps/" + town + ".csv");
    int lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    CHECK(lines == 1 + rj[Town(town)]["episodes"][0]["steps"].get<int>());
  }
  // --gui: sumo-gui through libtraci (on a virtual display), one window for
  // all episodes, and stdout still pure JSON.
  const std::string exec_log = dir + "/gui_exec.txt";
  RunResult gui = RunEgads("eval --run " + dir + " --net " + Town("town03") +
                               " --episodes 2 --gui --delay 0 --set env.vehicles=5 env.max_steps=15 --json",
                           true, "xvfb-run -a strace -f -e trace=execve -o " + exec_log);
  INFO(gui.out);
  REQUIRE(gui.exit_code == 0);
  CHECK(nlohmann::json::parse(gui.out)[Town("town03")]["episodes"].size() == 2);
  // A successful execve of sumo-gui; strace splits the call into
  // "<unfinished ...>" and "<... execve resumed> = 0" lines of the same pid
  // when another process makes a syscall in between.
  int gui_starts = 0;
  std::set<std::string> split_gui_execs;  // pids
  std::ifstream exec_lines(exec_log);
  for (std::string line; std::getline(exec_lines, line);) {
    const std::string pid = line.substr(0, line.find(' '));
    const bool gui_exec = line.find("execve(\"") != std::string::npos && line.find("sumo-gui\", [") != std::string::npos;
    const bool succeeded = line.find("= 0") != std::string::npos;
    if (gui_exec && succeeded) {
      ++gui_starts;
    } else if (gui_exec && line.find("<unfinished") != std::string::npos) {
      split_gui_execs.insert(pid);
    } else if (line.find("<... execve resumed>") != std::string::npos && split_gui_execs.erase(pid) > 0 && succeeded) {
      ++gui_starts;
    }
  }
  CHECK(gui_starts == 1);
  // Evaluation drives the actor's weight average (agent.actor_ema), or with
  // --trained-actor the actor itself: the same episode, other actions.
  auto first_actions = [&](const std::string& flag, const std::string& out) {
    RunResult r = RunEgads("eval --run " + dir + " --net " + Town("town03") + " --episodes 1 --set env.max_steps=5 " +
                           flag + " --steps-csv " + out);
    INFO(r.out);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains(flag.empty() ? "driving the actor's weight average" : "driving the trained actor"));
    std::ifstream csv(out + "/town03.csv");
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    std::vector<std::string> cells;
    std::stringstream cells_in(row);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    REQUIRE(cells.size() > 6);
    return cells[5] + "," + cells[6];  // accel_action, steer_action
  };
  CHECK(first_actions("", dir + "/steps_average") != first_actions("--trained-actor", dir + "/steps_trained"));
  // --best drives RUN/best, the agent of the best evaluation round, and says which round that was.
  RunResult best = RunEgads("eval --run " + dir + " --net " + Town("town03") + " --episodes 1 --set env.max_steps=5 --best --json");
  INFO(best.out);
  REQUIRE(best.exit_code == 0);
  CHECK_THAT(best.out, Catch::Contains("best checkpoint: step") && Catch::Contains("evaluation round"));
  std::filesystem::create_directories(dir + "/no_best");  // a run without a best: its config only
  std::filesystem::copy_file(dir + "/config.json", dir + "/no_best/config.json", std::filesystem::copy_options::overwrite_existing);
  RunResult no_best = RunEgads("eval --run " + dir + "/no_best --best");
  CHECK(no_best.exit_code != 0);
  CHECK_THAT(no_best.out, Catch::Contains("no_best/best/agent") && Catch::Contains("best checkpoint"));
  RunResult agent_key = RunEgads("eval --run " + dir + " --set agent.batch=3");
  CHECK(agent_key.exit_code == 2);
  CHECK_THAT(agent_key.out, Catch::Contains("--set") && Catch::Contains("agent.batch=3"));
  // The policy drives a render: one frame per step, H.264, HUD beside the view.
  RunResult render = RunEgads("render --run " + dir + " --steps 9 --episodes 20 --no-png --video-size 128 --set env.max_steps=4 --out " +
                              dir + "/watch");
  INFO(render.out);
  REQUIRE(render.exit_code == 0);
  const auto [codec, frames] = VideoCodecAndFrames(dir + "/watch/birdeye.mp4");
  CHECK(codec == "avc1");
  CHECK(frames == 9);
  CHECK_THAT(render.out, Catch::Contains("3 episode(s)") && Catch::Contains("episode 2: max_steps after 4 steps"));  // 4 + 4 + 1 frames
  RunResult render_best = RunEgads("render --run " + dir + " --best --steps 2 --no-png --video-size 64 --out " + dir + "/watch_best");
  INFO(render_best.out);
  CHECK(render_best.exit_code == 0);
  CHECK_THAT(render_best.out, Catch::Contains("best checkpoint: step"));
  RunResult best_alone = RunEgads("render --best --out " + dir + "/never");
  CHECK(best_alone.exit_code == 2);
  CHECK_THAT(best_alone.out, Catch::Contains("--best") && Catch::Contains("--run"));
  CHECK(RunEgads("render --run " + dir + " --obs lidar --out " + dir + "/watch2").exit_code == 2);
  RunResult report = RunEgads("report --run " + dir);
  CHECK(report.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/report.png"));
  // Training again into the same directory without --resume is refused.
  RunResult again = RunEgads("train --net " + Town("town05") + " --config " + std::string(EGADS_SOURCE_DIR) +
                             "/configs/smoke.json --steps 200 --quiet --out " + dir + tiny);
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.out, Catch::Contains("--resume"));
  CHECK(RunEgads("eval --checkpoint /no/such/run").exit_code == 2);
  // A checkpoint whose state lacks a counter, or has a broken RNG state, is
  // named, not a crash or a hang.
  for (const std::string& edit : {std::string("episodes"), std::string("rng")}) {
    const std::string copy = dir + "_" + edit;
    std::filesystem::remove_all(copy);
    std::filesystem::copy(dir, copy, std::filesystem::copy_options::recursive | std::filesystem::copy_options::copy_symlinks);
    const std::string state_path = copy + "/checkpoint/state.json";
    nlohmann::json state = nlohmann::json::parse(std::ifstream(state_path));
    if (edit == "rng") state["rng"] = "12 garbage";
    else state.erase(edit);
    std::ofstream(state_path) << state.dump();
    RunResult resumed = RunEgads("train --out " + copy + " --resume --quiet");
    INFO(resumed.out);
    CHECK(resumed.exit_code == 2);
    CHECK_THAT(resumed.out, Catch::Contains("state.json"));
  }
}

TEST_CASE("cli: study runs configs x seeds as train processes, tabulates them, and --resume skips finished runs") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/cli_study";
  std::filesystem::remove_all(dir);
  const std::string args =
      "study --net " + Town("town05") + " --configs " + std::string(EGADS_SOURCE_DIR) + "/configs/smoke.json" +
      " --seeds 3,4 --steps 120 --eval-every 120 --eval-episodes 1 --parallel 2 --threads 1 --out " + dir +
      " --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16 --set agent.cnn_depth=4"
      " --set agent.batch=2 --set agent.chunk=4 --set agent.horizon=3 --set env.vehicles=20"
      " --set train.prefill_steps=60 --set train.train_every=30 --set train.train_iters=1"
      " --set train.checkpoint_every=60 --final-episodes 2";
  RunResult first = RunEgads(args);
  INFO(first.out);
  REQUIRE(first.exit_code == 0);
  for (const char* f : {"study.json", "study.md", "study.png", "smoke_s3/metrics.jsonl", "smoke_s4/train.log",
                        "smoke_s3/final_eval.json", "smoke_s4/final_eval.json", "smoke_s3/final_eval_best.json",
                        "smoke_s4/final_eval_best.json"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  CHECK_FALSE(std::filesystem::exists(dir + "/smoke_s3/final_eval.json.tmp"));
  nlohmann::json j = nlohmann::json::parse(std::ifstream(dir + "/study.json"));
  REQUIRE(j["runs"].size() == 2);
  CHECK(j["runs"][1]["seed"] == 4);
  CHECK(j["runs"][0]["finished"] == true);
  CHECK(j["runs"][0]["evals"].size() >= 1);
  CHECK(j["runs"][1]["final_eval"]["episodes"] == 2);  // the final checkpoint, on more episodes than a round's 1
  CHECK(j["runs"][1]["final_eval_best"]["episodes"] == 2);  // and the best one (egads eval --best)
  CHECK(j["runs"][1]["best_env_steps"].get<int64_t>() == 120);
  CHECK_THAT(first.out, Catch::Contains("| smoke_s3 |") && Catch::Contains("ASD 50 m") &&
                            Catch::Contains("final eval: ASD (m) / OR / collision rate (episodes)") &&
                            Catch::Contains(" (2) |"));
  // Again without --resume: refused; with it: nothing left to run.
  RunResult again = RunEgads(args);
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.out, Catch::Contains("--resume"));
  RunResult resumed = RunEgads(args + " --resume");
  CHECK(resumed.exit_code == 0);
  CHECK_THAT(resumed.out, Catch::Contains("0 to run") && !Catch::Contains("final evaluation"));
  // A finished run that lacks its final evaluation gets it on --resume.
  std::filesystem::remove(dir + "/smoke_s4/final_eval.json");
  RunResult evaluated = RunEgads(args + " --resume");
  INFO(evaluated.out);
  CHECK(evaluated.exit_code == 0);
  CHECK_THAT(evaluated.out, Catch::Contains("0 to run, 1 final evaluation(s) to run") &&
                                Catch::Contains("final evaluation of smoke_s4 (final_eval.json)"));
  CHECK(std::filesystem::exists(dir + "/smoke_s4/final_eval.json"));

  // study.md: every round of each run and its final evaluation, with the
  // shares of episodes stuck and at the destination.
  std::ifstream md_file(dir + "/study.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)), std::istreambuf_iterator<char>());
  CHECK_THAT(md, Catch::Contains("| stuck | destination |") && Catch::Contains("| smoke_s3 | final | 2 eval |") &&
                     Catch::Contains("| smoke_s4 | final | 2 eval |") &&
                     Catch::Contains("| smoke_s4 | final, best (120) | 2 eval |"));

  // Both runs in one report: a PNG of six charts, and a CSV with one row per
  // evaluation round and training episode of each run.
  const std::string png = dir + "/compare.png", csv = dir + "/compare.csv";
  RunResult report = RunEgads("report --run " + dir + "/smoke_s3 --run " + dir + "/smoke_s4 --png " + png + " --csv " + csv);
  INFO(report.out);
  REQUIRE(report.exit_code == 0);
  CHECK_THAT(report.out, Catch::Contains("smoke_s3 (") && Catch::Contains("smoke_s4 (") &&
                             Catch::Contains("| stuck | destination |"));
  const cv::Mat chart = cv::imread(png);
  CHECK(chart.cols == 2 * 560);
  CHECK(chart.rows == 3 * 340);
  std::map<std::string, int> rows, expected;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  CHECK(line.rfind("run,kind,env_steps,wall_h,episodes,ASD", 0) == 0);
  CHECK(line.find(",stuck_rate,destination_rate") != std::string::npos);
  while (std::getline(in, line)) {
    const std::string run = line.substr(0, line.find(','));
    const std::string kind = line.substr(run.size() + 1, line.find(',', run.size() + 1) - run.size() - 1);
    ++rows[std::filesystem::path(run).filename().string() + "/" + kind];
  }
  for (const char* run : {"smoke_s3", "smoke_s4"}) {
    std::ifstream metrics(dir + "/" + run + "/metrics.jsonl");
    for (std::string l; std::getline(metrics, l);) {
      const nlohmann::json j = nlohmann::json::parse(l);
      if (j["kind"] == "episode" || (j["kind"] == "eval" && j.contains("summary")))
        ++expected[std::string(run) + "/" + j["kind"].get<std::string>()];
    }
  }
  CHECK(rows == expected);
  CHECK(expected["smoke_s3/eval"] >= 1);
}

TEST_CASE("cli: demo record, convert --from, info --json, bad FCD exits 2 naming the file") {
  const std::string dir = (std::filesystem::temp_directory_path() / ("egads_cli_demo_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  const std::string config = std::string(EGADS_SOURCE_DIR) + "/configs/nfrl_sc_demo.json";
  for (const char* sub : {"demo record --help", "demo convert --help", "demo info --help"}) {
    RunResult help = RunEgads(sub);
    CHECK(help.exit_code == 0);
    CHECK_THAT(help.out, Catch::Contains("--"));
  }
  RunResult rec = RunEgads("demo record --net " + Town("town05") + " --episodes 1 --config " + config +
                           " --set env.vehicles=30 --out " + dir + "/rec");
  REQUIRE(rec.exit_code == 0);
  CHECK_THAT(rec.out, Catch::Contains("recorded 1 expert episodes"));
  RunResult conv = RunEgads("demo convert --from " + dir + "/rec --config " + config + " --obs birdeye,lidar --out " +
                            dir + "/d.h5 --quiet");
  REQUIRE(conv.exit_code == 0);
  RunResult info = RunEgads("demo info " + dir + "/d.h5 --json", true);
  REQUIRE(info.exit_code == 0);
  nlohmann::json j = nlohmann::json::parse(info.out);
  // One recorded drive; SUMO's lane changes are instantaneous, and the
  // converter splits a track where it jumps, so it may hold more episodes.
  const int episodes = j["episodes"].get<int>();
  CHECK(episodes >= 1);
  CHECK_THAT(conv.out, Catch::Contains(std::to_string(episodes) + " episodes"));
  CHECK(j["steps"].get<int>() >= 100);
  CHECK(j["observations"].size() == 2);
  long long accel = 0;
  for (long long n : j["accel_histogram"].get<std::vector<long long>>()) accel += n;
  CHECK(accel == j["steps"].get<long long>());

  std::ofstream(dir + "/bad.xml") << "<fcd-export>\n<timestep time=\"0.0\">\n<vehicle id=\"ego\" x=\"1\"/>\n";
  RunResult bad = RunEgads("demo convert --fcd " + dir + "/bad.xml --net " + Town("town05") + " --ego ego --config " +
                           config + " --out " + dir + "/bad.h5");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Catch::Contains(dir + "/bad.xml:3"));
  CHECK_FALSE(std::filesystem::exists(dir + "/bad.h5"));
  RunResult no_demos = RunEgads("train --net " + Town("town05") + " --config " + config + " --steps 10 --out " + dir +
                                "/run");
  CHECK(no_demos.exit_code == 2);
  CHECK_THAT(no_demos.out, Catch::Contains("agent.bc_weight"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("cli: a SIGTERM to the study alone stops its runs at a checkpoint, and the study exits") {
  const std::string dir = std::string(EGADS_BINARY_DIR) + "/test_data/cli_study_term";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string cmd =
      std::string(EGADS_BINARY_DIR) + "/egads study --net " + Town("town05") + " --configs " +
      std::string(EGADS_SOURCE_DIR) + "/configs/smoke.json --seeds 1 --steps 100000 --eval-every 100000 --threads 1"
      " --out " + dir + "/study --set agent.belief=16 --set agent.stoch=4 --set agent.hidden=16"
      " --set agent.cnn_depth=4 --set agent.batch=2 --set agent.chunk=4 --set env.vehicles=20"
      " --set train.prefill_steps=100000 > " + dir + "/log 2>&1 & echo $! > " + dir + "/pid";
  REQUIRE(std::system(cmd.c_str()) == 0);
  pid_t pid = 0;
  std::ifstream(dir + "/pid") >> pid;
  REQUIRE(pid > 0);
  const std::string metrics = dir + "/study/smoke_s1/metrics.jsonl";
  for (int i = 0; i < 600 && !(std::filesystem::exists(metrics) && std::filesystem::file_size(metrics) > 0); ++i)
    usleep(100000);  // the run's first episode is logged
  REQUIRE(std::filesystem::exists(metrics));
  REQUIRE(kill(pid, SIGTERM) == 0);
  bool exited = false;
  for (int i = 0; i < 600 && !exited; ++i) {
    usleep(100000);
    exited = waitpid(pid, nullptr, WNOHANG) == pid || kill(pid, 0) != 0;
  }
  if (!exited) kill(-pid, SIGKILL), kill(pid, SIGKILL);
  std::stringstream log;
  log << std::ifstream(dir + "/log").rdbuf();
  INFO(log.str());
  REQUIRE(exited);
  CHECK_THAT(log.str(), Catch::Contains("--resume continues"));
  CHECK(std::filesystem::exists(dir + "/study/smoke_s1/checkpoint/state.json"));
}
