// Streams a SUMO FCD file (--fcd-output) one <timestep> at a time, so that
// files of any size are read in bounded memory.
//
//   egads::demo::FcdReader fcd("runs/demos/episode_0000.fcd.xml");
//   egads::demo::FcdTimestep step;
//   while (fcd.Next(&step))
//     for (const egads::demo::FcdVehicle& v : step.vehicles) use(v.id, v.x, v.y, v.angle, v.speed);
//
// Every malformed input (not FCD, a missing or non-numeric attribute, time
// going backwards, a file cut off before </fcd-export>) throws IoError with
// "path:line" and what was expected there. <person> and <container>
// elements are skipped. Positions are SUMO's: x, y of the front bumper
// centre, angle in degrees clockwise from north.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace egads::demo {

struct FcdVehicle {
  std::string id, type, lane;  // type and lane are empty when the file leaves them out
  double x = 0, y = 0, z = 0, angle_deg = 0, speed_mps = 0;
  long line = 0;
};

struct FcdTimestep {
  double time_s = 0;
  long line = 0;
  std::vector<FcdVehicle> vehicles;
};

class FcdReader {
 public:
  explicit FcdReader(std::string path);  // IoError when it cannot be opened
  ~FcdReader();
  FcdReader(const FcdReader&) = delete;
  FcdReader& operator=(const FcdReader&) = delete;

  // The next timestep into *out; false at </fcd-export>.
  bool Next(FcdTimestep* out);
  const std::string& path() const { return path_; }
  long line() const { return line_; }
  long long bytes_read() const { return bytes_; }

 private:
  struct Tag {
    std::string name;
    std::vector<std::pair<std::string, std::string>> attributes;
    bool closing = false;      // </name>
    bool self_closing = false; // <name ... />
    long line = 0;
  };
  int Get();   // next byte or EOF
  int Peek();
  bool NextTag(Tag* tag);  // false at end of file
  void SkipUntil(const char* terminator);
  [[noreturn]] void Fail(long line, const std::string& expected) const;
  const std::string* Find(const Tag& tag, const char* name) const;
  double Number(const Tag& tag, const char* name, bool required, double fallback = 0) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  size_t pos_ = 0, end_ = 0;
  long line_ = 1;
  long long bytes_ = 0;
  bool started_ = false, finished_ = false;
  double last_time_ = -1e300;
};

}  // namespace egads::demo
