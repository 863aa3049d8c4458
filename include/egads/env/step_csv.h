// Every step of driven episodes as one CSV row: where the ego was, how fast,
// the action taken (normalised accel and steer) and the actual wheel angle,
// its lane offset and progress, the route's signed turn within 20 m, the
// front and lateral TTC with their vehicles, every reward term of f1 and f2,
// and the termination on an episode's last step. egads drive and egads eval
// write it (--steps-csv); tools/corner_value.py reads it.
//
//   egads::StepCsv csv("steps.csv");           // IoError when it cannot be written
//   const egads::StepResult& r = env.Step(accel, steer);
//   csv.Write(/*episode=*/1, /*step=*/1, env, r);
#pragma once

#include <fstream>
#include <string>

#include "egads/env/driving_env.h"

namespace egads {

class StepCsv {
 public:
  // Writes the header; throws IoError naming `path` when it cannot.
  explicit StepCsv(const std::string& path);
  // The row of a step just driven in `env` (episode and step counted from 1).
  void Write(int episode, int step, const DrivingEnv& env, const StepResult& r);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace egads
