// SPDX-License-Identifier: MIT
// felis: train, evaluate and fly the falling-cat robot. `felis --help` lists the commands.
#include <cstdio>
#include <exception>
#include <map>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "felis/sim/robot_params.hpp"
#include "ranks.hpp"

namespace {

int RunFelis(int argc, char** argv) {
  CLI::App app{
      "felis: a cat-inspired robot that rights itself in free fall (Bullet plant, "
      "fixed-point firmware, Sarsa)"};
  app.require_subcommand(1);
  app.fallthrough();  // `felis params --check --robot FILE` reads as `felis --robot FILE ...`
  felis::tools::CommonOptions common;
  common.robot_params_path = felis::sim::DefaultRobotParamsPath();
  app.add_option("--robot", common.robot_params_path, "robot parameter file (JSON)")
      ->capture_default_str();

  std::map<CLI::App*, felis::tools::CommandAction> actions;
  auto add = [&](CLI::App* sub, felis::tools::CommandAction run) { actions[sub] = std::move(run); };
  CLI::App* drop = app.add_subcommand("drop", "drop the robot once and print the landing");
  add(drop, felis::tools::AddDropCommand(*drop, common));
  CLI::App* train = app.add_subcommand("train", "learn a policy with Sarsa in the plant");
  add(train, felis::tools::AddTrainCommand(*train, common));
  CLI::App* improve = app.add_subcommand(
      "improve", "improve a learnt table by rollouts: each action tried at each decision");
  add(improve, felis::tools::AddImproveCommand(*improve, common));
  CLI::App* eval = app.add_subcommand("eval", "fly a policy from many initial conditions");
  add(eval, felis::tools::AddEvalCommand(*eval, common));
  CLI::App* plan = app.add_subcommand("plan",
                                      "search open-loop actions for the best landing: "
                                      "the physical bound of a drop");
  add(plan, felis::tools::AddPlanCommand(*plan, common));
  CLI::App* export_cmd = app.add_subcommand(
      "export", "write a table's deployable form: one action per state, for the MCU's flash");
  add(export_cmd, felis::tools::AddExportCommand(*export_cmd, common));
  CLI::App* demo = app.add_subcommand("demo", "fly, evaluate and write the report page");
  add(demo, felis::tools::AddDemoCommand(*demo, common));
  CLI::App* plant = app.add_subcommand("plant", "the plant as the robot's servos + IMU on CAN");
  add(plant, felis::tools::AddPlantCommand(*plant, common));
  CLI::App* pil = app.add_subcommand(
      "pil", "processor in the loop: the Cortex-M image under QEMU flies the plant over CAN");
  add(pil, felis::tools::AddPilCommand(*pil, common));
  CLI::App* params =
      app.add_subcommand("params", "print the robot parameter schema or check a file");
  add(params, felis::tools::AddParamsCommand(*params, common));
  felis::tools::AddValueChecks(app);  // last: it checks every option declared above

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, run] : actions) {
      if (!sub->parsed()) continue;
      // These spread their work over mpirun's ranks; the others run as one process.
      const std::string name = sub->get_name();
      if (name != "train" && name != "improve" && name != "eval" && name != "plan") {
        felis::tools::RequireSingleRank(name);
      }
      return run();
    }
  } catch (const std::exception& e) {
    felis::tools::ReportError(e.what());
    return 1;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  felis::tools::StartRanks(&argc, &argv);  // under mpirun/srun: one of its ranks
  const int status = RunFelis(argc, argv);
  felis::tools::FinishRanks(status);
  return status;
}
