// SPDX-License-Identifier: MIT

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "commands.hpp"
#include "felis/sim/evaluation.hpp"
#include "felis/sim/state_spaces.hpp"
#include "felis/sim/trainer.hpp"
#include "felis/sim/variation.hpp"
#include "parse_int.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "run_control.hpp"

namespace felis::tools {
namespace {

struct TrainOptions {
  std::string mode = "paper";
  int episodes = -1;
  uint64_t seed = 1;
  int threads = 0;
  std::string out_dir = "out/train-paper";
  std::string resume_dir;
  double checkpoint_s = 10.0;
  std::string noise = "auto";
  std::string prior_action = "centre";
  std::string reward = "landing";
  bool force = false;
  sim::SarsaConfig cfg;
};

std::string Text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Every option that defines the run, as given and as the checkpoint holds it. Given with
// another value on --resume, it would be ignored: RefuseResumeConflicts refuses it instead.
std::vector<ResumeSetting> ResumeSettings(const CLI::App& app, const TrainOptions& o,
                                          const CheckpointMeta& saved, int prior_action,
                                          bool noise) {
  const sim::SarsaConfig& c = o.cfg;
  const sim::SarsaConfig& m = saved.cfg;
  auto given = [&app](const char* name) { return app.get_option(name)->count() > 0; };
  auto number = [&](const char* name, double got, double had) {
    return ResumeSetting{name, given(name), got != had, Text(got), Text(had)};
  };
  auto flag = [&](const char* name, bool had) {
    return ResumeSetting{name, given(name), !had, "", had ? "it on" : "it off"};
  };
  auto on_off = [](bool v) { return std::string(v ? "on" : "off"); };
  return {
      number("--episodes", o.episodes, m.episodes),
      ResumeSetting{"--seed", given("--seed"), o.seed != m.seed, std::to_string(o.seed),
                    std::to_string(m.seed)},
      number("--alpha", c.alpha, m.alpha),
      number("--gamma", c.gamma, m.gamma),
      number("--lambda", c.lambda, m.lambda),
      flag("--expected", m.expected),
      flag("--mirror", m.mirror),
      number("--epsilon-start", c.epsilon_start, m.epsilon_start),
      number("--epsilon-end", c.epsilon_end, m.epsilon_end),
      number("--q-init", c.q_init, m.q_init),
      number("--batch", c.batch, m.batch),
      ResumeSetting{"--reward", given("--reward"), sim::RewardFromName(o.reward) != m.reward,
                    o.reward, sim::RewardName(m.reward)},
      ResumeSetting{"--prior-action", given("--prior-action"), prior_action != m.prior_action,
                    o.prior_action, std::to_string(m.prior_action)},
      ResumeSetting{"--noise", given("--noise"), noise != saved.sensor_noise, o.noise,
                    on_off(saved.sensor_noise)},
  };
}

int ParsePriorAction(const std::string& text, int num_actions) {
  if (text == "centre") return num_actions / 2;
  if (text == "none") return -1;
  long a = -1;
  if (!ParseWholeLong(text, &a) || a < 0 || a >= num_actions) {
    throw std::runtime_error("--prior-action: " + text + " is not centre, none or an action 0.." +
                             std::to_string(num_actions - 1));
  }
  return static_cast<int>(a);
}

// "16 x 8 x 2 x 5 x 5": the bins of each dimension, read from the space so --help follows it.
std::string BinCounts(const fw::StateSpace& space) {
  std::string out;
  for (int i = 0; i < space.num_dims; ++i) {
    out += (i > 0 ? " x " : "") + std::to_string(space.dim[i].bins);
  }
  return out;
}

}  // namespace

CommandAction AddTrainCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<TrainOptions>();
  app.add_option("--mode", o->mode,
                 "paper: the seed paper's Sarsa (psi x theta " + BinCounts(fw::PaperStateSpace()) +
                     ", from 180 deg); extended: psi x psi near upright x sign of theta x joint "
                     "angles (" +
                     BinCounts(sim::ExtendedStateSpace()) +
                     "), any roll and |pitch| <= 15 deg, sensor noise, 10 % robot randomization")
      ->capture_default_str()
      ->check(CLI::IsMember(sim::StateSpaceNames()));
  app.add_option("--episodes", o->episodes, "episodes to train (default 5000)")
      ->check(CLI::Range(1, 10000000));
  app.add_option("--seed", o->seed, "training seed")->capture_default_str();
  app.add_option("--threads", o->threads,
                 "worker threads (per MPI rank under mpirun; default: all cores); the result "
                 "does not depend on it")
      ->check(CLI::Range(1, 256));
  CLI::Option* out =
      app.add_option("--out", o->out_dir,
                     "output directory: policy.qtab, learning.csv, checkpoint (extended default: "
                     "out/train-extended); refused if it holds a run already, unless --force")
          ->capture_default_str();
  app.add_flag("--force", o->force,
               "overwrite the run that --out holds (its checkpoint, table and curves)");
  app.add_option("--alpha", o->cfg.alpha, "Sarsa step size")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  app.add_option("--reward", o->reward,
                 "landing reward: landing (the paper's: 1 - (|psi| + |theta| + tilt) / 270 deg) or "
                 "excess-tilt (1 - (tilt - |theta0|) / 45 deg: the pitch the body cannot correct "
                 "taken out); both + 0.5 on its feet, -1 if it never lands")
      ->capture_default_str()
      ->check(CLI::IsMember({"landing", "excess-tilt"}));
  app.add_option("--gamma", o->cfg.gamma, "discount per policy period")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--lambda", o->cfg.lambda,
                 "eligibility-trace decay of Sarsa(lambda): 0 one-step, 1 Monte Carlo")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--expected", o->cfg.expected,
               "Expected Sarsa: bootstrap on the epsilon-greedy mean of the next state's values");
  app.add_flag("--mirror", o->cfg.mirror,
               "also learn from each episode's left-right mirror image (roll and servo 2 "
               "negated): twice the data, exact but for servo 2's 3 mm lateral offset");
  app.add_option("--epsilon-start", o->cfg.epsilon_start, "exploration at the first episode")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--epsilon-end", o->cfg.epsilon_end, "exploration at the last episode")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option(
         "--q-init", o->cfg.q_init,
         "initial value of every entry: while it is above what the search has found, untried "
         "actions look better (optimism is the exploration)")
      ->capture_default_str()
      ->check(CLI::Range(-10.0, 10.0));
  app.add_option("--noise", o->noise,
                 "IMU noise and bias in the episodes: on, off, or auto (paper: off, as in the "
                 "paper's simulator; extended: on)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--prior-action", o->prior_action,
                 "action that unvisited states command: an index 0..24, centre (both servos "
                 "at 0 deg) or none (index 0, the firmware's tie-break)")
      ->capture_default_str();
  app.add_option("--batch", o->cfg.batch,
                 "episodes per round (the result depends on it, not on "
                 "--threads)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--resume", o->resume_dir,
                 "continue the interrupted run in this directory, with its checkpoint's "
                 "settings: only --threads and --checkpoint-every may be given anew (others "
                 "are refused unless equal to the checkpoint's)")
      ->excludes(out)
      ->excludes(app.get_option("--force"));
  app.add_option("--checkpoint-every", o->checkpoint_s,
                 "seconds between checkpoints (one is written at the start as well, so an "
                 "interrupted run can always resume)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  return [&app, &common, o]() {
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    const bool resuming = !o->resume_dir.empty();
    // A checkpoint's mode fixes the table's shape: --mode may be left out on --resume, and a
    // different one is refused before the table is read.
    const bool mode_given = app.get_option("--mode")->count() > 0;
    const std::string mode = resuming ? LoadCheckpointMode(o->resume_dir) : o->mode;
    if (resuming) {
      RefuseResumeConflicts(o->resume_dir, {{"--mode", mode_given, o->mode != mode, o->mode, mode}},
                            "--threads and --checkpoint-every");
    }
    sim::SarsaConfig cfg = o->cfg;
    cfg.seed = o->seed;
    cfg.reward = sim::RewardFromName(o->reward);
    if (o->episodes > 0) cfg.episodes = o->episodes;
    const bool extended = mode == "extended";
    cfg.prior_action = ParsePriorAction(o->prior_action, params.ActionCount());
    const bool noise = o->noise == "auto" ? extended : o->noise == "on";
    const fw::StateSpace space = sim::StateSpaceByName(mode);
    sim::InitialSampler sampler = [](uint64_t) { return sim::PostureDeg{180.0, 0.0}; };
    if (extended) sampler = [](uint64_t seed) { return sim::RandomOrientation(seed); };
    auto make_params_sampler = [extended](bool with_noise) -> sim::ParamsSampler {
      return [extended, with_noise](const sim::RobotParams& p, uint64_t seed) {
        sim::RobotParams r =
            extended ? sim::RandomizeParams(p, sim::kExtendedRandomizePct, seed) : p;
        return with_noise ? r : sim::WithoutSensorNoise(r);
      };
    };
    std::string dir = o->out_dir;
    if (extended && dir == "out/train-paper") dir = "out/train-extended";
    sim::Trainer trainer(params, cfg, space, sampler, make_params_sampler(noise));
    bool run_noise = noise;
    if (resuming) {
      dir = o->resume_dir;
      sim::QFunction q = trainer.q();
      std::vector<sim::EpisodeResult> history;
      const CheckpointMeta meta = LoadCheckpoint(dir, &q, &history);
      TrainOptions given = *o;
      given.episodes = cfg.episodes;
      RefuseResumeConflicts(dir, ResumeSettings(app, given, meta, cfg.prior_action, noise),
                            "--threads and --checkpoint-every");
      run_noise = meta.sensor_noise;
      trainer = sim::Trainer(params, meta.cfg, space, sampler, make_params_sampler(run_noise));
      trainer.Restore(std::move(q), std::move(history));
      std::fprintf(stderr, "resuming %s at episode %d of %d\n", dir.c_str(), meta.episodes_done,
                   meta.cfg.episodes);
    }
    if (!resuming) PrepareNewRunDirectory(dir, o->force);
    EnsureDirectory(dir);
    const auto pool = MakeWorkPool(o->threads);
    InstallStopSignals();
    const CheckpointMeta meta{mode, trainer.config(), run_noise, 0};
    auto save = [&]() {
      CheckpointMeta m = meta;
      m.episodes_done = trainer.episodes_done();
      SaveCheckpoint(dir, m, trainer.q(), trainer.history());
    };
    auto stop = [&]() {  // the checkpoint of the last whole round
      save();
      std::fprintf(stderr,
                   "\ninterrupted at episode %d: checkpoint saved; continue with "
                   "felis train --mode %s --resume %s\n",
                   trainer.episodes_done(), mode.c_str(), dir.c_str());
      ExitInterrupted();
    };
    // Alone, a stop lets the round under way finish (seconds) and saves it; under mpirun, which
    // kills the ranks 1 s after forwarding the signal, the round is dropped and saving is at once.
    if (UnderMpi()) pool->SetStop(StopRequested, stop);
    // At once, so a run stopped in any way before the first interval is resumable too.
    save();
    Progress progress("train", trainer.config().episodes, trainer.episodes_done());
    const auto started = std::chrono::steady_clock::now();
    auto last_save = started;
    while (!trainer.finished()) {
      if (StopRequested()) stop();
      trainer.RunRound(*pool);
      const auto& h = trainer.history();
      double recent = 0;
      const size_t k = std::min<size_t>(h.size(), 100);
      for (size_t i = h.size() - k; i < h.size(); ++i) recent += sim::ScoredTiltDeg(h[i].landing);
      progress.Update(trainer.episodes_done(),
                      "tilt(last 100) " +
                          std::to_string(static_cast<int>(recent / static_cast<double>(k))) +
                          " deg");
      if (std::chrono::steady_clock::now() - last_save >
          std::chrono::duration<double>(o->checkpoint_s)) {
        save();
        last_save = std::chrono::steady_clock::now();
      }
    }
    save();
    progress.Finish();
    ReportBalance(*pool, SecondsSince(started));
    const std::vector<uint8_t> table = trainer.ExportTable();
    WriteFileAtomic(dir + "/policy.qtab", std::string(table.begin(), table.end()));
    std::printf("trained %d episodes -> %s/policy.qtab (%zu bytes), %s/learning.csv\n",
                trainer.episodes_done(), dir.c_str(), table.size(), dir.c_str());
    return 0;
  };
}

}  // namespace felis::tools
