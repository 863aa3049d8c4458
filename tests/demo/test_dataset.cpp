// HDF5 demonstration dataset (demo/dataset.h): round trips, errors, atomic
// writes, and the layout as h5py sees it.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "egads/common/error.h"
#include "egads/demo/dataset.h"

namespace fs = std::filesystem;
using egads::demo::DatasetInfo;
using egads::demo::DatasetWriter;
using egads::demo::DemoEpisode;
using egads::demo::ReadDatasetInfo;
using egads::demo::ReadDemoEpisode;

namespace {

// A path under the temp directory that no other test (or process) uses;
// removes the file and its .tmp on scope exit.
class TempPath {
 public:
  explicit TempPath(const std::string& suffix) {
    static int counter = 0;
    std::random_device rd;
    path_ = (fs::temp_directory_path() /
             ("egads_demo_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + "_" +
              std::to_string(rd()) + suffix))
                .string();
  }
  ~TempPath() {
    std::error_code ec;
    fs::remove(path_, ec);
    fs::remove(path_ + ".tmp", ec);
  }
  const std::string& str() const { return path_; }

 private:
  std::string path_;
};

constexpr int kSize = 16;

// An episode of n steps whose every value depends on `seed`.
DemoEpisode MakeEpisode(int n, int seed) {
  DemoEpisode e;
  e.net = "networks/town" + std::to_string(seed) + ".net.xml";
  e.source = "fcd/drive_" + std::to_string(seed) + ".xml";
  e.ego_id = "veh" + std::to_string(seed);
  e.fit_rms_position_m = 0.25 + seed;
  e.fit_rms_heading_rad = 0.01 * (seed + 1);
  e.fit_rms_speed_mps = 0.125;
  e.fit_max_position_m = 1.5 + seed;
  e.obs_options = {{"size_px", kSize}, {"meters_per_px", 0.5}, {"layers", {"road", "cars"}}};
  e.height = kSize;
  e.width = kSize;
  for (const std::string type : {"birdeye", "lidar"}) {
    e.channels[type] = 3;
    std::vector<uint8_t>& bytes = e.observations[type];
    bytes.resize(static_cast<size_t>(n + 1) * kSize * kSize * 3);
    for (size_t i = 0; i < bytes.size(); ++i)
      bytes[i] = static_cast<uint8_t>((i * 7 + seed * 13 + type.size()) % 251);
  }
  for (int t = 0; t < n; ++t) {
    e.actions.push_back(static_cast<float>(std::sin(t + seed)));
    e.actions.push_back(static_cast<float>(-0.5 + 0.1 * (t % 10)));
    e.rewards.push_back(0.5f * t - seed);
    e.terminations.push_back(t == n - 1 && seed % 2 == 0);
    e.truncations.push_back(t == n - 1 && seed % 2 == 1);
    e.infos["f1"].push_back(0.1f * t);
    e.infos["speed"].push_back(5.0f + t + seed);
  }
  return e;
}

void RequireSame(const DemoEpisode& a, const DemoEpisode& b) {
  CHECK(a.net == b.net);
  CHECK(a.source == b.source);
  CHECK(a.ego_id == b.ego_id);
  CHECK(a.fit_rms_position_m == b.fit_rms_position_m);
  CHECK(a.fit_rms_heading_rad == b.fit_rms_heading_rad);
  CHECK(a.fit_rms_speed_mps == b.fit_rms_speed_mps);
  CHECK(a.fit_max_position_m == b.fit_max_position_m);
  CHECK(a.obs_options == b.obs_options);
  CHECK(a.height == b.height);
  CHECK(a.width == b.width);
  CHECK(a.channels == b.channels);
  CHECK(a.observations == b.observations);
  CHECK(a.actions == b.actions);
  CHECK(a.rewards == b.rewards);
  CHECK(a.terminations == b.terminations);
  CHECK(a.truncations == b.truncations);
  CHECK(a.infos == b.infos);
}

// Writes MakeEpisode(5, 0) and MakeEpisode(3, 1) to path.
void WriteTwoEpisodes(const std::string& path) {
  DatasetWriter writer(path, {{"net", "networks/town.net.xml"}, {"dt_s", 0.1}, {"seed", 7}});
  writer.Add(MakeEpisode(5, 0));
  writer.Add(MakeEpisode(3, 1));
  writer.Close();
}

std::string IoErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const egads::IoError& e) {
    return e.what();
  }
  FAIL("no IoError thrown");
  return "";
}

}  // namespace

TEST_CASE("DatasetWriter round-trips episodes and totals", "[demo]") {
  TempPath path(".h5");
  const DemoEpisode e0 = MakeEpisode(5, 0), e1 = MakeEpisode(3, 1);
  {
    DatasetWriter writer(path.str(),
                         {{"net", "networks/town.net.xml"}, {"dt_s", 0.1}, {"seed", 7}});
    writer.Add(e0);
    writer.Add(e1);
    CHECK(writer.episodes() == 2);
    CHECK(writer.steps() == 8);
    CHECK_FALSE(fs::exists(path.str()));  // only the .tmp until Close
    writer.Close();
  }
  REQUIRE(fs::exists(path.str()));
  CHECK_FALSE(fs::exists(path.str() + ".tmp"));

  const DatasetInfo info = ReadDatasetInfo(path.str());
  CHECK(info.episodes == 2);
  CHECK(info.steps == 8);
  CHECK(info.format_version == "egads-demo-1");
  CHECK(info.attributes ==
        nlohmann::json{{"net", "networks/town.net.xml"}, {"dt_s", 0.1}, {"seed", 7}});

  RequireSame(ReadDemoEpisode(path.str(), 0), e0);
  RequireSame(ReadDemoEpisode(path.str(), 1), e1);
}

TEST_CASE("An episode without steps keeps its single observation", "[demo]") {
  TempPath path(".h5");
  const DemoEpisode e = MakeEpisode(0, 2);
  REQUIRE(e.observations.at("birdeye").size() == kSize * kSize * 3);
  {
    DatasetWriter writer(path.str());
    writer.Add(e);
    writer.Close();
  }
  CHECK(ReadDatasetInfo(path.str()).steps == 0);
  CHECK(ReadDatasetInfo(path.str()).attributes == nlohmann::json::object());
  RequireSame(ReadDemoEpisode(path.str(), 0), e);
}

TEST_CASE("Reading a missing, non-HDF5 or foreign file gives IoError naming the path", "[demo]") {
  TempPath missing(".h5");
  CHECK_THAT(IoErrorMessage([&] { ReadDatasetInfo(missing.str()); }),
             Catch::Contains(missing.str()));
  CHECK_THAT(IoErrorMessage([&] { ReadDemoEpisode(missing.str(), 0); }),
             Catch::Contains(missing.str()));

  TempPath text(".h5");
  std::ofstream(text.str()) << "not an HDF5 file\n";
  const std::string message = IoErrorMessage([&] { ReadDatasetInfo(text.str()); });
  CHECK_THAT(message, Catch::Contains(text.str()));
  CHECK_THAT(message, Catch::Contains("not an HDF5 file"));
  CHECK_THAT(IoErrorMessage([&] { ReadDemoEpisode(text.str(), 0); }), Catch::Contains(text.str()));
}

TEST_CASE("ReadDemoEpisode names the episode it cannot find", "[demo]") {
  TempPath path(".h5");
  WriteTwoEpisodes(path.str());
  for (int index : {2, -1}) {
    const std::string message = IoErrorMessage([&] { ReadDemoEpisode(path.str(), index); });
    CHECK_THAT(message, Catch::Contains(path.str()));
    CHECK_THAT(message, Catch::Contains("episode_" + std::to_string(index)));
  }
}

TEST_CASE("A writer destroyed without Close leaves no file", "[demo]") {
  TempPath path(".h5");
  {
    DatasetWriter writer(path.str());
    writer.Add(MakeEpisode(2, 0));
    CHECK(fs::exists(path.str() + ".tmp"));
  }
  CHECK_FALSE(fs::exists(path.str()));
  CHECK_FALSE(fs::exists(path.str() + ".tmp"));

  // The same when an exception unwinds the writer.
  try {
    DatasetWriter writer(path.str());
    writer.Add(MakeEpisode(2, 0));
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(path.str()));
  CHECK_FALSE(fs::exists(path.str() + ".tmp"));
}

TEST_CASE("A writer in a missing directory gives IoError naming the file", "[demo]") {
  TempPath dir("_no_such_dir");
  const std::string path = (fs::path(dir.str()) / "demos.h5").string();
  CHECK_THAT(IoErrorMessage([&] { DatasetWriter writer(path); }), Catch::Contains(path));
}

TEST_CASE("DemoEpisode::Validate names the inconsistent field", "[demo]") {
  auto message = [](const DemoEpisode& e) {
    try {
      e.Validate();
    } catch (const std::logic_error& ex) {
      return std::string(ex.what());
    }
    return std::string("valid");
  };
  CHECK(message(MakeEpisode(4, 0)) == "valid");
  CHECK(message(DemoEpisode{}) == "valid");

  DemoEpisode e = MakeEpisode(4, 0);
  e.actions.pop_back();
  CHECK_THAT(message(e), Catch::Contains("actions"));
  e = MakeEpisode(4, 0);
  e.actions[3] = 1.5f;
  CHECK_THAT(message(e), Catch::Contains("actions[3]"));
  e = MakeEpisode(4, 0);
  e.terminations.push_back(0);
  CHECK_THAT(message(e), Catch::Contains("terminations"));
  e = MakeEpisode(4, 0);
  e.truncations[1] = 2;
  CHECK_THAT(message(e), Catch::Contains("truncations[1]"));
  e = MakeEpisode(4, 0);
  e.infos["speed"].pop_back();
  CHECK_THAT(message(e), Catch::Contains("infos['speed']"));
  e = MakeEpisode(4, 0);
  e.observations["lidar"].resize(10);
  CHECK_THAT(message(e), Catch::Contains("observations['lidar']"));
  e = MakeEpisode(4, 0);
  e.channels.erase("lidar");
  CHECK_THAT(message(e), Catch::Contains("channels"));
  e = MakeEpisode(4, 0);
  e.height = 0;
  CHECK_THAT(message(e), Catch::Contains("height"));

  TempPath path(".h5");
  DatasetWriter writer(path.str());
  e = MakeEpisode(4, 0);
  e.rewards.pop_back();
  CHECK_THROWS_AS(writer.Add(e), std::logic_error);
  CHECK(writer.episodes() == 0);
}

TEST_CASE("DatasetWriter rejects root attributes it cannot store", "[demo]") {
  TempPath path(".h5");
  CHECK_THROWS_AS(DatasetWriter(path.str(), {{"total_steps", 3}}), std::logic_error);
  CHECK_THROWS_AS(DatasetWriter(path.str(), {{"nested", {{"a", 1}}}}), std::logic_error);
  CHECK_THROWS_AS(DatasetWriter(path.str(), {{"flag", true}}), std::logic_error);
  CHECK_THROWS_AS(DatasetWriter(path.str(), nlohmann::json::array({1, 2})), std::logic_error);
  CHECK_FALSE(fs::exists(path.str() + ".tmp"));
}

TEST_CASE("h5py reads the Minari layout", "[demo][python]") {
  if (std::system("/usr/bin/python3 -c \"import h5py\" >/dev/null 2>&1") != 0) {
    WARN("skipped: /usr/bin/python3 cannot import h5py");
    return;
  }
  TempPath path(".h5"), script(".py"), output(".txt");
  WriteTwoEpisodes(path.str());
  const DemoEpisode e0 = MakeEpisode(5, 0);

  std::ostringstream py;
  py << "import json, sys\n"
        "import h5py\n"
        "def text(v):\n"
        "    return v.decode() if isinstance(v, bytes) else str(v)\n"
        "f = h5py.File(sys.argv[1], 'r')\n"
        "assert int(f.attrs['total_episodes']) == 2, f.attrs['total_episodes']\n"
        "assert int(f.attrs['total_steps']) == 8, f.attrs['total_steps']\n"
        "assert text(f.attrs['format_version']) == 'egads-demo-1'\n"
        "assert text(f.attrs['net']) == 'networks/town.net.xml'\n"
        "for i, n in enumerate([5, 3]):\n"
        "    g = f['episode_%d' % i]\n"
        "    assert int(g.attrs['id']) == i and int(g.attrs['total_steps']) == n\n"
        "    assert text(g.attrs['ego_id']) == 'veh%d' % i\n"
        "    assert json.loads(text(g.attrs['obs_options']))['size_px'] == 16\n"
        "    for t in ('birdeye', 'lidar'):\n"
        "        d = g['observations'][t]\n"
        "        assert d.dtype == 'uint8', (t, d.dtype)\n"
        "        assert d.shape == (n + 1, 16, 16, 3), (t, d.shape)\n"
        "        assert d.chunks == (1, 16, 16, 3), (t, d.chunks)\n"
        "        assert d.compression == 'gzip', (t, d.compression)\n"
        "    assert g['actions'].dtype == 'float32' and g['actions'].shape == (n, 2)\n"
        "    assert g['rewards'].dtype == 'float32' and g['rewards'].shape == (n,)\n"
        "    for k in ('terminations', 'truncations'):\n"
        "        assert g[k].dtype == 'uint8' and g[k].shape == (n,), (k, g[k].dtype, g[k].shape)\n"
        "    for k in ('f1', 'speed'):\n"
        "        assert g['infos'][k].dtype == 'float32' and g['infos'][k].shape == (n,)\n"
        "g = f['episode_0']\n"
        "assert int(g['observations']['birdeye'][5, 15, 14, 2]) == "
     << int(e0.observations.at("birdeye")[((5 * kSize + 15) * kSize + 14) * 3 + 2])
     << "\n"
        "assert float(g['rewards'][4]) == "
     << e0.rewards[4]
     << "\n"
        "assert int(g['terminations'][4]) == 1\n"
        "print('ok')\n";
  std::ofstream(script.str()) << py.str();

  const std::string command =
      "/usr/bin/python3 " + script.str() + " " + path.str() + " > " + output.str() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(output.str());
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  INFO(out);
  CHECK(status == 0);
  CHECK_THAT(out, Catch::Contains("ok"));
}

TEST_CASE("dataset: the stored frame matches the options it was written from, and names the first key that differs") {
  egads::ObservationOptions o;
  o.types = {"birdeye"};
  o.speed_gauge_mps = 12.0;
  const nlohmann::json stored = egads::demo::ObsOptionsJson(o);
  CHECK(stored["types"] == nlohmann::json({"birdeye"}));
  CHECK(!egads::demo::CompareFrame(stored, o));
  egads::ObservationOptions run = o;
  run.route_width_m = 2.5;
  const auto m = egads::demo::CompareFrame(stored, run);
  REQUIRE(m);
  CHECK(m->key == "route_width_m");
  CHECK(m->want == 2.5);
  CHECK(m->has == Approx(0.75));
  // A dataset written before a key existed counts as drawn with its default.
  nlohmann::json old = stored;
  old.erase("speed_gauge_mps");
  old.erase("traffic_lights");
  CHECK(egads::demo::CompareFrame(old, o)->key == "speed_gauge_mps");
  o.speed_gauge_mps = 0.0;
  CHECK(!egads::demo::CompareFrame(old, o));
}
