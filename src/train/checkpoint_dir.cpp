#include "egads/train/checkpoint_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "egads/common/error.h"

namespace egads {
namespace {

namespace fs = std::filesystem;

void FsyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw IoError(path, "a file or directory to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw IoError(path, "a file or directory to sync", "fsync failed");
}

std::string SlotName(const std::string& prefix, int64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%09lld", static_cast<long long>(step));
  return prefix + buf;
}

// The step of a slot directory name "<prefix>000001234", if it is one.
std::optional<int64_t> SlotStep(const std::string& prefix, const std::string& name) {
  if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size()) return std::nullopt;
  const std::string digits = name.substr(prefix.size());
  for (char c : digits)
    if (c < '0' || c > '9') return std::nullopt;
  return std::stoll(digits);
}

// The env_steps of a complete legacy checkpoint directory (its state.json
// was written last), if it is one.
std::optional<int64_t> LegacyStep(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_symlink(dir, ec) || !fs::is_directory(dir, ec)) return std::nullopt;
  std::ifstream in(dir / "state.json");
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in, nullptr, true, true).at("env_steps").get<int64_t>();
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

void FsyncTree(const std::string& path) {
  std::vector<std::string> dirs;
  for (const auto& e : fs::recursive_directory_iterator(path)) {
    if (e.is_regular_file()) FsyncPath(e.path().string());
    else if (e.is_directory()) dirs.push_back(e.path().string());
  }
  for (const std::string& d : dirs) FsyncPath(d);
  FsyncPath(path);
}

CheckpointDir::CheckpointDir(std::string run_dir, std::string name)
    : run_dir_(std::move(run_dir)), name_(std::move(name)), prefix_(name_ + "-") {}

std::optional<std::string> CheckpointDir::NewestComplete() const {
  std::optional<std::string> best;
  int64_t best_step = -1;
  std::error_code ec;
  if (!fs::is_directory(run_dir_, ec)) return std::nullopt;
  for (const auto& e : fs::directory_iterator(run_dir_)) {
    const std::string name = e.path().filename().string();
    std::optional<int64_t> step = SlotStep(prefix_, name);
    if (step && e.is_directory() && fs::exists(e.path() / "state.json") && *step > best_step)
      best_step = *step, best = name;
  }
  return best;
}

// Layouts of earlier versions, for the training checkpoint only: a real
// checkpoint/ directory, and the checkpoint.old/ + checkpoint.tmp/ pair a
// kill between two renames left.
std::vector<std::string> CheckpointDir::LegacyNames() const {
  if (name_ != "checkpoint") return {};
  return {name_, name_ + ".old", name_ + ".tmp"};
}

bool CheckpointDir::HasAny() const {
  if (NewestComplete()) return true;
  for (const std::string& legacy : LegacyNames())
    if (LegacyStep(fs::path(run_dir_) / legacy)) return true;
  std::error_code ec;
  return fs::exists(path() + "/state.json", ec);
}

void CheckpointDir::PointAt(const std::string& name) {
  const std::string link_tmp = run_dir_ + "/" + name_ + ".link.tmp";
  std::error_code ec;
  fs::remove(link_tmp, ec);
  fs::create_directory_symlink(name, link_tmp, ec);
  if (ec) throw IoError(link_tmp, "a symbolic link to the new checkpoint", ec.message());
  fs::rename(link_tmp, path(), ec);  // atomic: readers see the old checkpoint or the new one
  if (ec) throw IoError(path(), "a replaceable checkpoint link", ec.message());
  FsyncPath(run_dir_);
}

std::optional<std::string> CheckpointDir::Recover() {
  std::error_code ec;
  if (!fs::is_directory(run_dir_, ec)) return std::nullopt;
  // Half-written saves.
  for (const auto& e : fs::directory_iterator(run_dir_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix_, 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".tmp")
      fs::remove_all(e.path());
  }
  fs::remove(run_dir_ + "/" + name_ + ".link.tmp", ec);
  // Earlier layouts become slots.
  for (const std::string& legacy : LegacyNames()) {
    const fs::path p = fs::path(run_dir_) / legacy;
    if (fs::is_symlink(p, ec)) continue;
    if (std::optional<int64_t> step = LegacyStep(p)) {
      const fs::path slot = fs::path(run_dir_) / SlotName(prefix_, *step);
      if (fs::exists(slot)) fs::remove_all(p);
      else fs::rename(p, slot);
    } else if (fs::exists(p, ec)) {
      fs::remove_all(p);  // incomplete: its state.json, written last, is missing
    }
  }
  std::optional<std::string> newest = NewestComplete();
  if (!newest) {
    fs::remove(path(), ec);  // a dangling link
    return std::nullopt;
  }
  const fs::path link = path();
  if (!fs::is_symlink(link, ec) || fs::read_symlink(link, ec).string() != *newest) PointAt(*newest);
  return path();
}

std::string CheckpointDir::BeginSave(int64_t step) {
  const std::string tmp = run_dir_ + "/" + SlotName(prefix_, step) + ".tmp";
  fs::remove_all(tmp);
  std::error_code ec;
  fs::create_directories(tmp, ec);
  if (ec) throw IoError(tmp, "a writable checkpoint directory", ec.message());
  return tmp;
}

void CheckpointDir::Commit(const std::string& tmp, int64_t step, std::optional<int64_t> also_keep) {
  FsyncTree(tmp);
  const std::string name = SlotName(prefix_, step), slot = run_dir_ + "/" + name;
  std::error_code ec;
  if (fs::exists(slot)) {
    // Saved at this step already (stopped again right after a resume): the
    // complete one stays, the copy goes.
    fs::remove_all(tmp);
  } else {
    fs::rename(tmp, slot, ec);
    if (ec) throw IoError(slot, "a checkpoint directory", ec.message());
    FsyncPath(run_dir_);
  }
  // An earlier layout's real directory cannot be replaced by a link: make it a slot first.
  if (!fs::is_symlink(path(), ec) && fs::exists(path(), ec)) Recover();
  PointAt(name);
  // Only now the older slots go.
  DropSlotsExcept({step, also_keep.value_or(step)});
}

void CheckpointDir::KeepOnly(std::optional<int64_t> step) {
  std::error_code ec;
  if (!fs::is_directory(run_dir_, ec)) return;
  if (step && fs::exists(fs::path(run_dir_) / SlotName(prefix_, *step) / "state.json")) {
    if (!fs::is_symlink(path(), ec) || fs::read_symlink(path(), ec).string() != SlotName(prefix_, *step))
      PointAt(SlotName(prefix_, *step));
    DropSlotsExcept({*step, *step});
    return;
  }
  fs::remove(path(), ec);
  DropSlotsExcept({-1, -1});
}

void CheckpointDir::DropSlotsExcept(std::pair<int64_t, int64_t> keep) {
  for (const auto& e : fs::directory_iterator(run_dir_)) {
    const std::optional<int64_t> other = SlotStep(prefix_, e.path().filename().string());
    if (other && *other != keep.first && *other != keep.second) fs::remove_all(e.path());
  }
}

}  // namespace egads
