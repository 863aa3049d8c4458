// egads render: write the observation images of a drive as PNG frames and
// one MP4 per observation type.
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <sstream>

#include "egads/common/atomic_file.h"
#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/env/driving_env.h"

namespace egads::cli {
namespace {

struct RenderArgs {
  std::string net, routes, out, obs, mode = "random", policy = "sumo";
  int image_size = 128, steps = 200, vehicles = TrafficOptions{}.vehicles;
  uint64_t seed = 1;
};

std::string FileName(std::string type) {
  for (char& c : type)
    if (c == ':' || c == '+') c = '_';
  return type;
}

void RunRender(const RenderArgs& a) {
  if (a.out.empty()) throw egads::ConfigError("--out", "", "a directory to write frames into");
  if (a.steps < 1) throw egads::ConfigError("--steps", std::to_string(a.steps), "an integer >= 1");
  if (a.policy != "sumo" && a.policy != "random") throw egads::ConfigError("--policy", a.policy, "one of: sumo, random");
  EnvOptions opts;
  opts.net_file = a.net;
  opts.routes_file = a.routes;
  opts.mode = ParseRouteMode(a.mode, "--mode");
  opts.control = a.policy == "sumo" ? EgoControl::kSumoExpert : EgoControl::kAgent;
  opts.seed = a.seed;
  opts.traffic.vehicles = a.vehicles;
  opts.obs.types = a.obs.empty() ? BaseObservationTypes() : SplitList(a.obs);
  opts.obs.image_size_px = a.image_size;
  opts.obs.Validate();
  DrivingEnv env(opts);
  CreateDirectories(a.out, "the rendered frames, --out");
  std::mt19937_64 rng(a.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<cv::VideoWriter> videos(opts.obs.types.size());
  const Observation* obs = &env.Reset();
  int written = 0;
  for (int step = 0; step < a.steps; ++step) {
    for (size_t i = 0; i < obs->images.size(); ++i) {
      const std::string type = FileName(obs->images[i].name);
      const std::string dir = a.out + "/" + type;
      CreateDirectories(dir, "the rendered frames, --out");
      char name[32];
      std::snprintf(name, sizeof(name), "/%05d.png", step);
      const std::string png = dir + name;
      Rasterizer::WritePng(obs->images[i].image, png);
      // The video shows exactly the PNG (multi-channel images as RGB panels).
      cv::Mat frame = cv::imread(png, cv::IMREAD_COLOR);
      if (!videos[i].isOpened()) {
        const std::string mp4 = a.out + "/" + type + ".mp4";
        videos[i].open(mp4, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 10.0, frame.size());
        if (!videos[i].isOpened()) throw egads::IoError(mp4, "a writable MP4 file (OpenCV video writer)");
      }
      videos[i].write(frame);
    }
    ++written;
    const StepResult& r = env.Step(u(rng), u(rng));
    obs = r.obs;
    if (r.done) obs = &env.Reset();
  }
  std::cerr << "wrote " << written << " frames of " << opts.obs.types.size() << " observation type(s) to " << a.out
            << " (PNG per frame under <type>/, and <type>.mp4)\n";
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Write observation images (PNG frames and an MP4 per type) of a drive");
  cmd->add_option("--net", args->net, "SUMO network (.net.xml)")->required();
  cmd->add_option("--routes", args->routes, "Routes file");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--obs", args->obs,
                  "Observation types, comma-separated (birdeye, lidar, lidar_noground, semantic, fusion:a+b); default all");
  cmd->add_option("--image-size", args->image_size, "Image size in pixels (a multiple of 8)")->capture_default_str();
  cmd->add_option("--steps", args->steps, "Steps to render")->capture_default_str();
  cmd->add_option("--policy", args->policy, "sumo | random")->capture_default_str();
  cmd->add_option("--mode", args->mode, "random | roundabout")->capture_default_str();
  cmd->add_option("--vehicles", args->vehicles, "Background vehicles")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed")->check(kNonNegativeInt)->capture_default_str();
  cmd->callback([args] { RunRender(*args); });
}

}  // namespace egads::cli
