// egads study: configs x seeds trained on one network, sequentially or as
// parallel `egads train` processes, then the paper's sample-complexity tables
// and one chart of all runs (train/study.h).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "egads/common/atomic_file.h"
#include "egads/cli/commands.h"
#include "egads/common/error.h"
#include "egads/train/checkpoint_dir.h"
#include "egads/train/evaluate.h"
#include "egads/train/study.h"

extern char** environ;

namespace egads::cli {
namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string net, routes, mode, configs = "configs/nfrl_sc.json,configs/nfrl.json,configs/dreamer.json", seeds = "1,2",
                                 out, demos;
  std::vector<std::string> sets;
  int64_t steps = 0, eval_every = 2500;
  int eval_episodes = 10, parallel = 1, threads = 0, retries = 2, final_episodes = 0;
  bool resume = false, report_only = false;
};

std::atomic<bool> g_study_stop{false};
void OnStudySignal(int) { g_study_stop = true; }

std::string Stem(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  const size_t dot = name.rfind(".json");
  return dot == std::string::npos ? name : name.substr(0, dot);
}

std::string SelfExe() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw IoError("/proc/self/exe", "the path of the running egads binary", ec.message());
  return p.string();
}

// Starts an egads command for one run with its stderr appended to
// DIR/train.log, and its stdout there too or, if stdout_path is given, in
// that file.
pid_t Launch(const std::string& exe, const std::vector<std::string>& args, const std::string& log,
             const std::string& stdout_path = "") {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (stdout_path.empty())
    posix_spawn_file_actions_adddup2(&actions, 2, 1);
  else
    posix_spawn_file_actions_addopen(&actions, 1, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw IoError(exe, "an executable egads binary", std::strerror(rc));
  return pid;
}

void RunStudy(const StudyArgs& a) {
  if (a.out.empty()) throw ConfigError("--out", "", "a study directory");
  std::vector<std::string> configs = SplitList(a.configs);
  std::vector<uint64_t> seeds;
  for (const std::string& s : SplitList(a.seeds)) {
    try {
      size_t used = 0;
      seeds.push_back(std::stoull(s, &used));
      if (used != s.size()) throw std::invalid_argument(s);
    } catch (const std::exception&) {
      throw ConfigError("--seeds", s, "comma-separated non-negative integers");
    }
  }
  if (configs.empty()) throw ConfigError("--configs", a.configs, "one or more config files");
  if (seeds.empty()) throw ConfigError("--seeds", a.seeds, "one or more seeds");
  for (const std::string& c : configs)
    if (!fs::exists(c)) throw IoError(c, "a config file (configs/*.json)");
  std::vector<StudyRun> runs;
  for (const std::string& c : configs)
    for (uint64_t s : seeds) runs.push_back({Stem(c), s, a.out + "/" + Stem(c) + "_s" + std::to_string(s)});
  const std::vector<double> thresholds = {50.0, 100.0, 200.0};
  auto report = [&] {
    std::vector<RunCurve> curves;
    for (const StudyRun& r : runs) {
      curves.push_back(ReadRunCurve(r));
      if (a.steps > 0) curves.back().total_steps = a.steps;  // the study's budget, whatever the run was started with
    }
    WriteStudyReport(a.out, curves, thresholds);
    std::cout << StudyMarkdown(curves, thresholds);
    std::cerr << "wrote " << a.out << "/study.json, study.md, study.png\n";
  };
  if (a.report_only) return report();
  if (a.net.empty()) throw ConfigError("--net", "", "a SUMO network (.net.xml)");
  CreateDirectories(a.out, "the study directory, --out");

  // The argument list of each run: a new run, or --resume of an existing one.
  const std::string exe = SelfExe();
  struct Job {
    size_t run;
    std::vector<std::string> args;
    std::string eval_out;  // a final evaluation (egads eval of the finished run): the JSON file its stdout makes
    bool final_eval() const { return !eval_out.empty(); }
  };
  std::vector<Job> jobs;
  // Seed-major order: with fewer slots than runs, every config gets its
  // first seed before any gets its second.
  std::vector<size_t> order;
  for (size_t s = 0; s < seeds.size(); ++s)
    for (size_t c = 0; c < configs.size(); ++c) order.push_back(c * seeds.size() + s);
  // The arguments that continue a run from its checkpoint.
  auto resume_args = [&](const StudyRun& r) {
    std::vector<std::string> args = {"train", "--out", r.dir, "--quiet"};
    if (a.steps > 0) args.insert(args.end(), {"--steps", std::to_string(a.steps)});
    args.push_back("--resume");
    return args;
  };
  for (size_t i : order) {
    const StudyRun& r = runs[i];
    const bool started = CheckpointDir(r.dir).HasAny();
    if (started && !a.resume)
      throw ConfigError("--out", a.out, "a new study directory, or --resume to continue its runs (" + r.dir + " exists)");
    RunCurve curve = ReadRunCurve(r);
    if (a.steps > 0) curve.total_steps = a.steps;  // the study's budget decides what is finished
    if (started && curve.finished()) continue;
    std::vector<std::string> args;
    if (started) {
      args = resume_args(r);
    } else {
      args = {"train", "--out", r.dir, "--quiet"};
      if (a.steps > 0) args.insert(args.end(), {"--steps", std::to_string(a.steps)});
      if (fs::exists(r.dir)) fs::remove_all(r.dir);  // a run that never reached its first checkpoint
      args.insert(args.end(), {"--config", configs[i / seeds.size()], "--net", a.net, "--seed", std::to_string(r.seed),
                               "--set", "train.eval_every=" + std::to_string(a.eval_every), "--set",
                               "train.eval_episodes=" + std::to_string(a.eval_episodes)});
      if (!a.routes.empty()) args.insert(args.end(), {"--routes", a.routes});
      if (!a.demos.empty()) args.insert(args.end(), {"--demos", a.demos});
      if (!a.mode.empty()) args.insert(args.end(), {"--mode", a.mode});
      if (a.threads > 0) args.insert(args.end(), {"--set", "agent.threads=" + std::to_string(a.threads)});
      for (const std::string& s : a.sets) args.insert(args.end(), {"--set", s});
    }
    jobs.push_back({i, args});
  }
  // The final evaluations of a finished run: its last checkpoint
  // (final_eval.json) and its best one (final_eval_best.json, --best) on the
  // training network, deterministic actions, JSON written to a temporary
  // name and renamed once complete. One seed for every run, so that all of
  // them drive the same episodes, and not a training round's.
  constexpr int kFinalEvalSeed = 1000;
  auto final_eval_job = [&](size_t run, bool best) {
    std::vector<std::string> args = {"eval",   "--run", runs[run].dir, "--episodes", std::to_string(a.final_episodes),
                                     "--seed", std::to_string(kFinalEvalSeed), "--json"};
    if (best) args.push_back("--best");
    if (a.threads > 0) args.insert(args.end(), {"--threads", std::to_string(a.threads)});
    return Job{run, args, runs[run].dir + (best ? "/final_eval_best.json" : "/final_eval.json")};
  };
  // Those of the final evaluations not written yet.
  auto queue_final_evals = [&](size_t run) {
    const bool has_best = ReadBestCheckpoint(runs[run].dir).has_value();  // runs of earlier versions lack it
    for (bool best : {false, true}) {
      Job j = final_eval_job(run, best);
      if (!fs::exists(j.eval_out) && (!best || has_best)) jobs.push_back(j);
    }
  };
  const size_t train_jobs = jobs.size();
  if (a.final_episodes > 0)
    for (size_t i : order) {
      const bool queued = std::any_of(jobs.begin(), jobs.begin() + static_cast<std::ptrdiff_t>(train_jobs),
                                      [&](const Job& j) { return j.run == i; });
      if (!queued) queue_final_evals(i);
    }
  std::cerr << "[study] " << runs.size() << " runs, " << train_jobs << " to run, ";
  if (jobs.size() > train_jobs) std::cerr << jobs.size() - train_jobs << " final evaluation(s) to run, ";
  std::cerr << a.parallel << " at a time; logs in each run's train.log\n";
  // Without SA_RESTART, so that a signal interrupts waitpid below.
  struct sigaction stop_action {}, previous_int{}, previous_term{};
  stop_action.sa_handler = OnStudySignal;
  sigemptyset(&stop_action.sa_mask);
  sigaction(SIGINT, &stop_action, &previous_int);
  sigaction(SIGTERM, &stop_action, &previous_term);
  bool forwarded = false;
  std::map<pid_t, Job> running;
  size_t next = 0;
  int failures = 0;
  std::map<size_t, int> restarts;  // per run
  while (next < jobs.size() || !running.empty()) {
    while (!g_study_stop && next < jobs.size() && static_cast<int>(running.size()) < a.parallel) {
      const Job j = jobs[next++];
      CreateDirectories(runs[j.run].dir, "a run of the study");
      const std::string out = j.final_eval() ? j.eval_out + ".tmp" : "";
      running[Launch(exe, j.args, runs[j.run].dir + "/train.log", out)] = j;
      std::cerr << "[study] " << (j.final_eval() ? "final evaluation of " : "started ") << runs[j.run].Name()
                << (j.final_eval() ? " (" + fs::path(j.eval_out).filename().string() + ")" : std::string()) << "\n";
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        // Ctrl-C reaches the children too (same process group); a signal to
        // the study alone (kill PID) is passed on. They checkpoint and exit.
        if (g_study_stop && !forwarded) {
          for (const auto& [child, run] : running) kill(child, SIGTERM);
          forwarded = true;
        }
        continue;
      }
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const Job job = it->second;
    const size_t run = job.run;
    running.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (job.final_eval()) {
      const std::string& path = job.eval_out;
      std::error_code ignored;
      if (ok)
        fs::rename(path + ".tmp", path);
      else
        fs::remove(path + ".tmp", ignored);
      std::cerr << "[study] final evaluation of " << runs[run].Name()
                << (ok ? " written to " + path : std::string(" failed (see train.log)")) << "\n";
      failures += ok ? 0 : 1;
      if (ok) report();
      continue;
    }
    // A run killed by a signal it did not ask for (a SUMO assertion's abort,
    // the OOM killer) continues from its last checkpoint.
    if (WIFSIGNALED(status) && !g_study_stop && restarts[run] < a.retries && CheckpointDir(runs[run].dir).HasAny()) {
      ++restarts[run];
      std::cerr << "[study] " << runs[run].Name() << " was killed by signal " << WTERMSIG(status)
                << "; restarting it from its checkpoint (" << restarts[run] << " of " << a.retries << ")\n";
      jobs.push_back({run, resume_args(runs[run])});
      continue;
    }
    std::cerr << "[study] " << runs[run].Name() << (ok ? " finished" : " stopped with an error (see train.log)") << "\n";
    failures += ok ? 0 : 1;
    if (ok && a.final_episodes > 0 && !g_study_stop) {
      RunCurve curve = ReadRunCurve(runs[run]);
      if (a.steps > 0) curve.total_steps = a.steps;
      if (curve.finished()) queue_final_evals(run);  // not for a run stopped before its budget
    }
    report();  // a fresh table after every run
  }
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  report();
  if (g_study_stop) {
    std::cerr << "[study] stopped; the same command with --resume continues every unfinished run\n";
    std::exit(130);
  }
  if (failures > 0) throw SimError(std::to_string(failures) + " run(s) of the study failed; see their train.log");
}

}  // namespace

void AddStudyCommand(CLI::App& app) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study", "Train configs x seeds on one network and tabulate episodes / steps / hours to eval ASD 50, 100, 200 m");
  cmd->add_option("--net", a->net, "SUMO network (.net.xml)");
  cmd->add_option("--routes", a->routes, "Routes file");
  cmd->add_option("--mode", a->mode, "Ego route mode: random | roundabout");
  cmd->add_option("--configs", a->configs, "Config files, comma-separated")->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "Seeds, comma-separated")->capture_default_str();
  cmd->add_option("--steps", a->steps, "Environment steps per run (default: each config's train.total_steps)");
  cmd->add_option("--eval-every", a->eval_every, "Environment steps between evaluations")->capture_default_str();
  cmd->add_option("--eval-episodes", a->eval_episodes, "Episodes per evaluation (deterministic actions)")
      ->capture_default_str();
  cmd->add_option("--parallel", a->parallel, "Runs at a time, each its own process")->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads per run (agent.threads; default: the config's)")->check(kPositiveInt);
  cmd->add_option("--demos", a->demos, "Demonstration datasets passed to every run (egads train --demos)");
  cmd->add_option("--retries", a->retries,
                  "Restarts from its checkpoint of a run killed by a signal (a simulator abort, the OOM killer)")
      ->check(kNonNegativeInt)
      ->capture_default_str();
  cmd->add_option("--final-episodes", a->final_episodes,
                  "After a run reaches its budget, evaluate its final checkpoint on this many episodes into "
                  "RUN/final_eval.json, and its best one (egads eval --best) into RUN/final_eval_best.json; the "
                  "tables gain their ASD, OR and collision rate (0 = off)")
      ->check(kNonNegativeInt)
      ->capture_default_str();
  cmd->add_option("--set", a->sets, "Config override for every new run: section.key=value (repeatable)");
  cmd->add_option("--out", a->out, "Study directory: one run directory per config and seed")->required();
  cmd->add_flag("--resume", a->resume, "Continue every unfinished run in --out");
  cmd->add_flag("--report", a->report_only, "Only rewrite study.json, study.md and study.png from the runs");
  cmd->callback([a] { RunStudy(*a); });
}

}  // namespace egads::cli
