// Crash-safe checkpoints in a run directory: a kill at any instant leaves
// one complete checkpoint that OUT/checkpoint leads to (or that Recover finds).
//
//   egads::CheckpointDir slots("runs/x");
//   std::string tmp = slots.BeginSave(/*step=*/5000);   // runs/x/checkpoint-000005000.tmp/
//   ...write everything into tmp...
//   slots.Commit(tmp, 5000);      // fsync, rename, repoint runs/x/checkpoint, drop older slots
//   ...after a crash:
//   if (slots.Recover()) LoadFrom("runs/x/checkpoint");
//
// Layout: each save is a directory checkpoint-<step, 9 digits>/, written
// first as checkpoint-<step>.tmp/ and renamed only once every file in it is
// written and fsynced, so a directory without .tmp is always complete.
// OUT/checkpoint is a symbolic link to the newest one, replaced by an atomic
// rename of a new link over it; the previous slot is deleted only after
// that. Recover() repairs what a kill can leave: a missing or dangling link
// (points it at the newest complete slot), .tmp directories (deleted), and
// the layout of earlier versions (a real checkpoint/ directory, or
// checkpoint.old/ and checkpoint.tmp/ left between two renames).
//
// The same layout under another name holds other snapshots of a run:
// CheckpointDir(run, "best") is RUN/best -> RUN/best-<step>/, the agent of
// the best evaluation round so far (see Trainer). Its Commit can keep one
// older slot (the one the training checkpoint refers to), and KeepOnly puts
// the set back to that one on resume.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace egads {

// The name of a run's best-round snapshot: RUN/best -> RUN/best-<step>/.
inline constexpr const char* kBestCheckpoint = "best";

class CheckpointDir {
 public:
  explicit CheckpointDir(std::string run_dir, std::string name = "checkpoint");

  // The link readers use: RUN/checkpoint (RUN/<name>).
  std::string path() const { return run_dir_ + "/" + name_; }
  // True when a complete checkpoint exists in any form Recover accepts.
  bool HasAny() const;
  // Repairs leftovers (see above); afterwards path() is the newest complete
  // checkpoint, which is returned; nullopt when there is none.
  std::optional<std::string> Recover();
  // A fresh, empty directory to write the checkpoint of `step` into.
  std::string BeginSave(int64_t step);
  // Makes the checkpoint in `tmp` (from BeginSave) the current one; the
  // older slots go, except the one of step `also_keep`.
  void Commit(const std::string& tmp, int64_t step, std::optional<int64_t> also_keep = std::nullopt);
  // Leaves only the slot of `step` (the link pointing at it); with no step,
  // or when that slot is not complete, no slot and no link.
  void KeepOnly(std::optional<int64_t> step);

 private:
  std::optional<std::string> NewestComplete() const;  // directory name in run_dir_
  std::vector<std::string> LegacyNames() const;
  void PointAt(const std::string& name);              // atomically replaces the link
  void DropSlotsExcept(std::pair<int64_t, int64_t> keep);
  std::string run_dir_, name_, prefix_;
};

// fsync every file and directory under path, then path itself.
void FsyncTree(const std::string& path);

}  // namespace egads
