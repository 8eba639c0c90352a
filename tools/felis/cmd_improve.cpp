// SPDX-License-Identifier: MIT
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "checkpoint.hpp"
#include "commands.hpp"
#include "felis/sim/evaluation.hpp"
#include "felis/sim/rollout.hpp"
#include "felis/sim/variation.hpp"
#include "improve_checkpoint.hpp"
#include "policy_load.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "run_control.hpp"

namespace felis::tools {
namespace {

struct ImproveOptions {
  std::string policy = "extended";
  std::string noise = "on";
  bool no_mirror = false;
  int threads = 0;
  std::string out_dir = "out/improve";
  std::string resume_dir;
  double checkpoint_s = 10.0;
  bool force = false;
  sim::RolloutConfig cfg;
};

std::string Text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Every option that defines the run but its length, as given and as the checkpoint holds it.
std::vector<ResumeSetting> ResumeSettings(const CLI::App& app, const ImproveOptions& o,
                                          const ImproveCheckpoint& saved) {
  auto given = [&app](const char* name) { return app.get_option(name)->count() > 0; };
  const sim::RolloutConfig& c = o.cfg;
  const sim::RolloutConfig& m = saved.cfg;
  const std::string noise = saved.sensor_noise ? "on" : "off";
  return {
      {"--policy", given("--policy"), o.policy != saved.source, o.policy, saved.source},
      {"--drops", given("--drops"), c.drops != m.drops, std::to_string(c.drops),
       std::to_string(m.drops)},
      {"--seed", given("--seed"), c.seed != m.seed, std::to_string(c.seed), std::to_string(m.seed)},
      {"--min-samples", given("--min-samples"), c.min_samples != m.min_samples,
       std::to_string(c.min_samples), std::to_string(m.min_samples)},
      {"--margin", given("--margin"), c.margin_deg != m.margin_deg, Text(c.margin_deg),
       Text(m.margin_deg)},
      {"--no-mirror", given("--no-mirror"), m.mirror, "", "the mirror on"},
      {"--noise", given("--noise"), o.noise != noise, o.noise, noise},
  };
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The progress line: the drops of the iteration under way, or of the one just finished.
void ReportImproveProgress(const sim::RolloutImprover& improver, int drops, Progress* progress) {
  const bool fresh = improver.drops().empty();
  const auto& recent = fresh ? improver.history() : improver.drops();
  const size_t from = fresh ? recent.size() - std::min<size_t>(recent.size(), drops) : 0;
  std::vector<double> tilts;
  for (size_t i = from; i < recent.size(); ++i) {
    tilts.push_back(sim::ScoredTiltDeg(recent[i].landing));
  }
  progress->Update(improver.total_drops_done(),
                   "iteration " + std::to_string(improver.iteration() + (fresh ? 0 : 1)) +
                       ", median tilt " + std::to_string(static_cast<int>(Median(tilts) + 0.5)) +
                       " deg");
}

}  // namespace

CommandAction AddImproveCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<ImproveOptions>();
  app.add_option("--policy", o->policy,
                 "table to improve: paper, extended or a Q-value table file (not a deployable one)")
      ->capture_default_str();
  app.add_option("--drops", o->cfg.drops,
                 "training drops per iteration (any roll, |pitch| <= 15 deg, 10 % robot "
                 "randomization); each is flown once per decision and action: ~250 flights")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  CLI::Option* iterations =
      app.add_option("--iterations", o->cfg.iterations,
                     "improvement steps, each on fresh drops flown by the improved table; with "
                     "--resume, a new total that extends a run (finished or not)")
          ->capture_default_str()
          ->check(CLI::Range(1, 1000));
  app.add_option("--seed", o->cfg.seed, "seed of the drops")->capture_default_str();
  app.add_option("--min-samples", o->cfg.min_samples,
                 "samples a state needs (mirror images count) before its action may change")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--margin", o->cfg.margin_deg,
                 "mean landing-cost gain over the table's action, deg, needed to change a state")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("--no-mirror", o->no_mirror,
               "do not count each sample for its left-right mirror image too");
  app.add_option("--noise", o->noise, "IMU noise and bias in the drops")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--threads", o->threads,
                 "worker threads (per MPI rank under mpirun; default: all cores); the result "
                 "does not depend on it")
      ->check(CLI::Range(1, 256));
  CLI::Option* out = app.add_option("--out", o->out_dir,
                                    "output directory: policy.qtab, improve.csv, checkpoint; "
                                    "refused if it holds a run already, unless --force")
                         ->capture_default_str();
  app.add_flag("--force", o->force,
               "overwrite the run that --out holds (its checkpoint, table and drops)");
  app.add_option("--resume", o->resume_dir,
                 "continue the interrupted run in this directory, with its checkpoint's "
                 "settings: only --iterations, --threads and --checkpoint-every may be given "
                 "anew (others are refused unless equal to the checkpoint's)")
      ->excludes(out)
      ->excludes(app.get_option("--force"));
  app.add_option("--checkpoint-every", o->checkpoint_s,
                 "seconds between checkpoints (one is written at the start as well, so an "
                 "interrupted run can always resume)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  return [&app, &common, o, iterations]() {
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    ImproveCheckpoint meta{o->cfg, o->noise == "on", o->policy};
    meta.cfg.mirror = !o->no_mirror;
    std::string dir = o->out_dir;
    std::vector<uint8_t> start;
    if (!o->resume_dir.empty()) {
      dir = o->resume_dir;
      meta = LoadImproveMeta(dir);
      RefuseResumeConflicts(dir, ResumeSettings(app, *o, meta),
                            "--iterations, --threads and --checkpoint-every");
      // The run's other settings are the checkpoint's; only its length may be raised. The
      // drops of iteration k do not depend on the total, so the result equals a run started
      // with the new total.
      if (iterations->count() > 0) meta.cfg.iterations = o->cfg.iterations;
    } else {
      sim::Policy policy = LoadPolicyFile(o->policy, params);  // a bad table fails before any work
      sim::RequireQValues(policy, "felis improve");
      start = std::move(policy.bytes);
    }
    const bool noise = meta.sensor_noise;
    auto sampler = [](uint64_t seed) { return sim::RandomOrientation(seed); };
    auto robot = [noise](const sim::RobotParams& p, uint64_t seed) {
      const sim::RobotParams r = sim::RandomizeParams(p, sim::kExtendedRandomizePct, seed);
      return noise ? r : sim::WithoutSensorNoise(r);
    };
    if (start.empty()) {  // resuming: the checkpoint's base table (its CRC is checked below)
      start = LoadPolicyFile(dir + "/base.qtab", params).bytes;
    }
    sim::RolloutImprover improver(params, meta.cfg, std::move(start), sampler, robot);
    if (!o->resume_dir.empty()) {
      LoadImproveProgress(dir, &improver);
      if (improver.iteration() > meta.cfg.iterations) {
        throw std::runtime_error(
            dir + ": the checkpoint has finished " + std::to_string(improver.iteration()) +
            " iterations, more than --iterations " + std::to_string(meta.cfg.iterations));
      }
      std::fprintf(stderr, "resuming %s at iteration %d, drop %d of %d\n", dir.c_str(),
                   improver.iteration() + 1, improver.drops_done(), meta.cfg.drops);
    }
    if (o->resume_dir.empty()) PrepareNewRunDirectory(dir, o->force);
    EnsureDirectory(dir);
    const auto pool = MakeWorkPool(o->threads);
    InstallStopSignals();
    auto stop = [&]() {  // the checkpoint of the last whole round
      SaveImproveCheckpoint(dir, meta, improver);
      std::fprintf(stderr,
                   "\ninterrupted at iteration %d, drop %d: checkpoint saved; continue with "
                   "felis improve --resume %s\n",
                   improver.iteration() + 1, improver.drops_done(), dir.c_str());
      ExitInterrupted();
    };
    if (UnderMpi()) pool->SetStop(StopRequested, stop);  // as felis train: at once under mpirun
    // At once, so a run stopped in any way before the first interval is resumable too.
    SaveImproveCheckpoint(dir, meta, improver);
    const long total = static_cast<long>(meta.cfg.iterations) * meta.cfg.drops;
    Progress progress("improve", total, improver.total_drops_done());
    const auto started = std::chrono::steady_clock::now();
    auto last_save = started;
    while (!improver.finished()) {
      if (StopRequested()) stop();
      // One drop per worker: a checkpoint can follow every round.
      improver.RunRound(pool->Workers(), *pool);
      ReportImproveProgress(improver, meta.cfg.drops, &progress);
      if (std::chrono::steady_clock::now() - last_save >
          std::chrono::duration<double>(o->checkpoint_s)) {
        SaveImproveCheckpoint(dir, meta, improver);
        last_save = std::chrono::steady_clock::now();
      }
    }
    SaveImproveCheckpoint(dir, meta, improver);
    progress.Finish();
    ReportBalance(*pool, SecondsSince(started));
    const std::vector<uint8_t>& table = improver.table();
    WriteFileAtomic(dir + "/policy.qtab", std::string(table.begin(), table.end()));
    const auto& h = improver.history();
    for (int i = 0; i < meta.cfg.iterations; ++i) {
      std::vector<double> tilts;
      int feet = 0;
      for (int k = 0; k < meta.cfg.drops; ++k) {
        const auto& d = h[static_cast<size_t>(i) * meta.cfg.drops + k];
        tilts.push_back(sim::ScoredTiltDeg(d.landing));
        feet += d.landing.on_feet ? 1 : 0;
      }
      const sim::ImproveStats& s = improver.stats()[i];
      std::printf(
          "iteration %d: %d drops, %d on feet, median tilt %.2f deg; %d states sampled, %d "
          "changed\n",
          i + 1, meta.cfg.drops, feet, Median(tilts), s.states_sampled, s.states_changed);
    }
    std::printf("improved -> %s/policy.qtab (%zu bytes), %s/improve.csv\n", dir.c_str(),
                table.size(), dir.c_str());
    return 0;
  };
}

}  // namespace felis::tools
