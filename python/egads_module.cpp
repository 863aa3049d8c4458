// The Python binding's native part (module egads._egads): the environment,
// a trained policy and the random policy, as thin wrappers over the C++
// classes. python/egads/__init__.py puts the Gymnasium API on top.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <memory>
#include <optional>
#include <string>

#include "egads/common/error.h"
#include "egads/env/driving_env.h"
#include "egads/env/random_policy.h"
#include "egads/env/route_follower.h"
#include "egads/sense/rasterizer.h"
#include "egads/train/evaluate.h"

namespace py = pybind11;

namespace egads {
namespace {

py::object JsonToPython(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// RewardTerms as a dict, built directly: a JSON round trip per step costs
// more than the step's rasterization.
py::dict TermsDict(const RewardTerms& t) {
  py::dict d;
  for (const auto& [name, value] : t.Named()) d[name] = value;
  return d;
}

py::object OptionalSeconds(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); }

// A copy of an observation image as a (H, W, C) uint8 array. The env reuses
// its image buffers at every step, so a view would change under the caller
// (a replay buffer of views would hold one frame many times).
py::array_t<uint8_t> ImageArray(const cv::Mat& m) {
  py::array_t<uint8_t> a({m.rows, m.cols, m.channels()});
  std::memcpy(a.mutable_data(), m.data, m.total() * m.elemSize());
  return a;
}

class PyDrivingEnv {
 public:
  PyDrivingEnv(const std::string& net, const std::string& routes, const std::string& obs, int image_size,
               const std::string& reward, uint64_t seed, int vehicles, const std::string& mode, int max_steps)
      : obs_type_(obs) {
    if (reward != "f1" && reward != "f2") throw ConfigError("reward", reward, "f1 or f2");
    use_f2_ = reward == "f2";
    EnvOptions o;
    o.net_file = net;
    o.routes_file = routes;
    o.mode = ParseRouteMode(mode, "mode");
    o.seed = seed;
    if (vehicles < 0) throw ConfigError("vehicles", std::to_string(vehicles), "an integer >= 0");
    o.traffic.vehicles = vehicles;
    o.termination.max_steps = max_steps;
    o.obs.types = {obs};
    o.obs.image_size_px = image_size;
    env_ = std::make_unique<DrivingEnv>(o);
    channels_ = ObservationChannels(obs);
  }

  py::tuple Reset(std::optional<uint64_t> seed) {
    CheckOpen();
    const Observation& obs = env_->Reset(seed);
    last_ = &obs.Get(obs_type_);
    py::dict info;
    info["route_length_m"] = env_->route().length_m;
    return py::make_tuple(ImageArray(*last_), info);
  }

  py::tuple Step(double accel, double steer) {
    CheckOpen();
    if (!(accel >= -1.0 && accel <= 1.0) || !(steer >= -1.0 && steer <= 1.0))
      throw ConfigError("action", std::to_string(accel) + ", " + std::to_string(steer),
                        "two numbers in [-1, 1] (accel, steer)");
    const StepResult& r = env_->Step(accel, steer);
    last_ = &r.obs->Get(obs_type_);
    const bool truncated = r.done && r.reason == TerminationReason::kMaxSteps;
    const bool terminated = r.done && !truncated;
    py::dict info;
    info["reward_terms"] = TermsDict(r.reward);
    info["front_ttc_s"] = OptionalSeconds(r.safety.front_ttc_s);
    info["lateral_ttc_s"] = OptionalSeconds(r.safety.lateral_ttc_s);
    info["lateral_offset_m"] = r.lateral_offset_m;
    info["route_progress_m"] = r.route_progress_m;
    info["speed_mps"] = env_->ego().speed_mps;
    info["action"] = py::make_tuple(r.action.x(), r.action.y());
    info["termination"] = ToString(r.reason);
    if (r.done) info["episode"] = JsonToPython(env_->episode().ToJson());  // the paper's metrics of the episode
    return py::make_tuple(ImageArray(*last_), use_f2_ ? r.reward.f2 : r.reward.f1, terminated, truncated, info);
  }

  // The last observation as an RGB image (multi-channel types as RGB panels).
  py::array_t<uint8_t> Render() const {
    if (last_ == nullptr) throw ConfigError("render()", "before reset()", "a call after reset()");
    cv::Mat bgr = Rasterizer::ToBgr(*last_), rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return ImageArray(rgb);
  }

  // The pure-pursuit route follower's action (7 m/s) for the current state:
  // a baseline driver on the ego's own dynamics.
  py::tuple FollowerAction() const {
    CheckOpen();
    const Eigen::Vector2d a = RouteFollower().Action(env_->ego(), env_->route().polyline_m, env_->options().ego);
    return py::make_tuple(a.x(), a.y());
  }

  void Close() {
    last_ = nullptr;
    env_.reset();  // libsumo holds one simulation per process: this frees it for the next env
  }

  int image_size() const { return env_ ? env_->options().obs.image_size_px : 0; }
  int channels() const { return channels_; }

 private:
  void CheckOpen() const {
    if (!env_) throw ConfigError("DrivingEnv", "closed", "an open environment (make a new one after close())");
  }

  std::string obs_type_;
  bool use_f2_ = true;
  int channels_ = 3;
  std::unique_ptr<DrivingEnv> env_;
  const cv::Mat* last_ = nullptr;
};

class PyPolicy {
 public:
  explicit PyPolicy(const std::string& run_dir)
      : config_(LoadRunDirConfig(run_dir)), agent_(LoadRunAgent(run_dir, config_)), state_(agent_->InitialState()) {}

  // obs: (S, S, C) uint8, as the env of the run's observation type gives it.
  py::array_t<float> Act(py::array_t<uint8_t, py::array::c_style | py::array::forcecast> obs) {
    const int s = config_.agent.image_size, c = config_.agent.channels;
    if (obs.ndim() != 3 || obs.shape(0) != s || obs.shape(1) != s || obs.shape(2) != c)
      throw ConfigError("obs", "an array of shape " + ShapeText(obs),
                        "(" + std::to_string(s) + ", " + std::to_string(s) + ", " + std::to_string(c) +
                            ") uint8, the run's " + config_.obs_type() + " observation");
    const std::vector<float> a = agent_->Act({obs.data(), s, s, c}, &state_, /*explore=*/false);
    py::array_t<float> out(static_cast<py::ssize_t>(a.size()));
    std::memcpy(out.mutable_data(), a.data(), a.size() * sizeof(float));
    return out;
  }
  void Reset() { state_ = agent_->InitialState(); }
  std::string obs_type() const { return config_.obs_type(); }
  int image_size() const { return config_.agent.image_size; }

 private:
  static std::string ShapeText(const py::array& a) {
    std::string t = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) t += (i ? ", " : "") + std::to_string(a.shape(i));
    return t + ")";
  }

  RunConfig config_;
  std::unique_ptr<agent::Agent> agent_;
  agent::ActState state_;
};

}  // namespace
}  // namespace egads

PYBIND11_MODULE(_egads, m) {
  using namespace egads;
  m.doc() = "egads: end-to-end driving agents in SUMO traffic (native part; use the egads package)";
  // Bad input raises ValueError (a key, flag or value) or OSError (a file), naming it.
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<IoError> io_error(m, "IoError", PyExc_OSError);
  static py::exception<SimError> sim_error(m, "SimError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const IoError& e) {
      io_error(e.what());
    } catch (const SimError& e) {
      sim_error(e.what());
    }
  });
  py::class_<PyDrivingEnv>(m, "NativeEnv")
      .def(py::init<const std::string&, const std::string&, const std::string&, int, const std::string&, uint64_t, int,
                    const std::string&, int>(),
           py::arg("net"), py::arg("routes") = "", py::arg("obs") = "birdeye", py::arg("image_size") = 64,
           py::arg("reward") = "f2", py::arg("seed") = 1, py::arg("vehicles") = TrafficOptions{}.vehicles,
           py::arg("mode") = "random", py::arg("max_steps") = TerminationOptions{}.max_steps)
      .def("reset", &PyDrivingEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyDrivingEnv::Step, py::arg("accel"), py::arg("steer"))
      .def("render", &PyDrivingEnv::Render)
      .def("follower_action", &PyDrivingEnv::FollowerAction)
      .def("close", &PyDrivingEnv::Close)
      .def_property_readonly("image_size", &PyDrivingEnv::image_size)
      .def_property_readonly("channels", &PyDrivingEnv::channels);
  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const std::string&>(), py::arg("run_dir"))
      .def("act", &PyPolicy::Act, py::arg("obs"), "Deterministic action (accel, steer) for the next observation")
      .def("reset", &PyPolicy::Reset, "Forget the episode (call at every env.reset())")
      .def_property_readonly("obs_type", &PyPolicy::obs_type)
      .def_property_readonly("image_size", &PyPolicy::image_size);
  py::class_<RandomPolicy>(m, "RandomPolicy")
      .def(py::init<uint64_t>(), py::arg("seed"))
      .def(
          "act", [](RandomPolicy& p, py::object) { const Eigen::Vector2d a = p.Action(); return py::make_tuple(a.x(), a.y()); },
          py::arg("obs") = py::none(), "U(-1, 1) accel and steer, the same sequence as egads drive --policy random --seed");
}
