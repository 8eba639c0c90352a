// SPDX-License-Identifier: MIT
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "drop_options.hpp"
#include "fault_option.hpp"
#include "felis/sim/closed_loop.hpp"
#include "felis/sim/open_loop.hpp"
#include "felis/sim/trace.hpp"
#include "parse_int.hpp"
#include "policy_load.hpp"

namespace felis::tools {
namespace {

struct DropCommandOptions {
  DropOptions drop;
  std::string actions, trace_path, policy, fault;
};

std::vector<int> ParseActions(const std::string& list) {
  // getline drops a last empty item: "3," would read as "3".
  if (!list.empty() && list.back() == ',') {
    throw std::invalid_argument("--actions: '" + list + "' ends with a comma");
  }
  std::vector<int> actions;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    long a = -1;
    if (!ParseWholeLong(item, &a) || a < -1000000 || a > 1000000) {
      throw std::invalid_argument("--actions: '" + item + "' is not an action index (0..24)");
    }
    actions.push_back(static_cast<int>(a));
  }
  return actions;
}

}  // namespace

CommandAction AddDropCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<DropCommandOptions>();
  AddDropOptions(app, &o->drop);
  app.add_option("--actions", o->actions,
                 "open-loop action indices 0..24, comma separated, one per policy period (0.1 s); "
                 "the last is held. Without it the servos hold neutral (the unlearned robot)");
  app.add_option("--policy", o->policy,
                 "fly the firmware controller with this table: paper, extended or a file")
      ->excludes(app.get_option("--actions"));
  app.add_option("--trace", o->trace_path, "write the 1 kHz time series as CSV to this file");
  AddFaultOption(app, &o->fault)->needs(app.get_option("--policy"));
  return [&common, o]() {
    const sim::FaultSchedule faults = FaultOfOption(o->fault);
    sim::RobotParams params = DropParams(common, o->drop);
    params.faults = faults;
    const std::vector<int> actions =
        o->actions.empty() ? std::vector<int>{} : ParseActions(o->actions);
    std::unique_ptr<std::ofstream> trace;
    if (!o->trace_path.empty()) {
      trace = std::make_unique<std::ofstream>(o->trace_path);
      if (!*trace) throw std::runtime_error(o->trace_path + ": cannot write trace");
      *trace << sim::TraceHeader() << "\n";
    }
    sim::PlantObserver observer;
    if (trace) observer = [&trace](const sim::Plant& p) { sim::WriteTraceRow(p, *trace); };
    const sim::DropSetup setup = DropSetupOf(o->drop);
    sim::LandingReport r;
    if (o->policy.empty()) {
      r = sim::RunOpenLoopDrop(params, setup, actions, observer);
    } else {
      const sim::Policy policy = LoadPolicyFile(o->policy, params);
      r = sim::FlyClosedLoop(params, setup, policy,
                             [&](const sim::Plant& p, const fw::TickOutputs&) {
                               if (observer) observer(p);
                             })
              .landing;
    }
    if (trace && !trace->flush()) throw std::runtime_error(o->trace_path + ": write failed");
    return PrintLanding(r, o->drop, params);
  };
}

}  // namespace felis::tools
