// SPDX-License-Identifier: MIT
// felis demo: fly the unlearned robot and the firmware with a table, run the Table II grid
// with the committed policies, and write one self-contained report.html (three.js and the
// data inlined) from the template in tools/report/. See tools/report/README.md.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "demo_data.hpp"
#include "demo_serve.hpp"
#include "felis/sim/policy_file.hpp"
#include "felis/sim/variation.hpp"
#include "policy_load.hpp"
#include "progress.hpp"
#include "run_control.hpp"

#ifndef FELIS_REPORT_DIR
#error "FELIS_REPORT_DIR (tools/report, with its npm packages) must be defined by the build"
#endif

namespace felis::tools {
namespace {

using nlohmann::json;

struct DemoOptions {
  std::string policy = "paper", out_dir = "out/demo";
  double psi0_deg = 180.0, theta0_deg = 0.0;
  uint64_t seed = 1;
  std::string noise = "off";
  int serve_port = -1;  // < 0: do not serve
  int threads = 0;
};

std::string ReadFile(const std::string& path, const char* hint) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read (" + hint + ")");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// JSON that is safe inside a <script> element: every '<' (only ever inside strings) escaped,
// so neither "</script>" nor "<!--" in the data or library text can end the element.
std::string ScriptSafeJson(const json& j) {
  const std::string s = j.dump();
  std::string out;
  out.reserve(s.size() + s.size() / 50);
  for (char c : s) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

void ReplaceOnce(std::string* text, const std::string& token, const std::string& value) {
  const size_t at = text->find(token);
  if (at == std::string::npos || text->find(token, at + 1) != std::string::npos) {
    throw std::runtime_error("report template: expected one " + token);
  }
  text->replace(at, token.size(), value);
}

// Paths on the page are shown relative to the source tree (config/policies/paper.qtab), not
// as this machine's absolute paths.
void ShortenPaths(json* j, const std::string& root) {
  if (j->is_string()) {
    std::string s = j->get<std::string>();
    for (size_t at; (at = s.find(root)) != std::string::npos;) s.erase(at, root.size());
    *j = s;
  } else if (j->is_structured()) {
    for (auto& item : *j) ShortenPaths(&item, root);
  }
}

std::string DirName(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// `felis train` writes DIR/policy.qtab + DIR/learning.csv; committed defaults sit beside each
// other as NAME.qtab + NAME-learning.csv.
std::string LearningCsvFor(const std::string& qtab_path) {
  const std::string suffix = ".qtab";
  if (qtab_path.size() > suffix.size() &&
      qtab_path.compare(qtab_path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string sibling =
        qtab_path.substr(0, qtab_path.size() - suffix.size()) + "-learning.csv";
    if (std::ifstream(sibling)) return sibling;
  }
  return DirName(qtab_path) + "/learning.csv";
}

void MakeDirs(const std::string& dir) {
  std::string partial;
  std::stringstream ss(dir);
  for (std::string part; std::getline(ss, part, '/');) {
    partial += part.empty() && partial.empty() ? "/" : part + "/";
    if (!part.empty() && ::mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error(dir + ": cannot create directory");
    }
  }
}

// The template, its script and style, and three.js from the npm package, found where the
// build says tools/report is (FELIS_REPORT_DIR in the environment overrides it).
struct ReportSources {
  std::string html, css, js;
  json libs;
};

ReportSources LoadReportSources() {
  const char* env = std::getenv("FELIS_REPORT_DIR");
  const std::string dir = env && *env ? env : FELIS_REPORT_DIR;
  ReportSources s;
  s.html = ReadFile(dir + "/report.html", "the page template");
  s.css = ReadFile(dir + "/report.css", "the page style");
  // One module script: the helpers first, then the page (they share its scope).
  for (const char* part : {"plot.js", "scene.js", "maps.js", "sphere.js", "report.js"}) {
    s.js += ReadFile(dir + "/" + part, "the page script") + "\n";
  }
  const char* npm_hint = "run `npm ci` in tools/report (tools/setup-debian.sh does)";
  const std::string three = dir + "/node_modules/three/";
  s.libs = {
      {"three_core", ReadFile(three + "build/three.core.js", npm_hint)},
      {"three_module", ReadFile(three + "build/three.module.js", npm_hint)},
      {"orbit_controls", ReadFile(three + "examples/jsm/controls/OrbitControls.js", npm_hint)},
      {"three_version", json::parse(ReadFile(three + "package.json", npm_hint))["version"]}};
  if (s.js.find("</script") != std::string::npos) {
    throw std::runtime_error(dir + "/report.js: must not contain </script");
  }
  return s;
}

// One named policy for the table, the curves and the map; absent or unusable gives a reason.
struct NamedPolicy {
  std::string name, path;
  std::unique_ptr<sim::Policy> policy;
  std::string reason;
};

NamedPolicy TryLoad(const std::string& name, const std::string& name_or_path,
                    const sim::RobotParams& params) {
  NamedPolicy p{name, sim::PolicyPath(name_or_path), nullptr, ""};
  if (!std::ifstream(p.path)) {
    p.reason = p.path + " not found (not trained yet)";
    return p;
  }
  try {
    p.policy = std::make_unique<sim::Policy>(LoadPolicyFile(name_or_path, params));
  } catch (const std::exception& e) {
    p.reason = e.what();
  }
  return p;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return buf;
}

int RunDemo(const CommonOptions& common, const DemoOptions& o) {
  const sim::RobotParams loaded = sim::LoadRobotParams(common.robot_params_path);
  const sim::RobotParams params = o.noise == "on" ? loaded : sim::WithoutSensorNoise(loaded);
  const ReportSources src = LoadReportSources();  // fail before the long steps
  const sim::Policy flown = LoadPolicyFile(o.policy, params);
  const int threads = ThreadsOrAllCores(o.threads);
  const sim::DropSetup setup{o.psi0_deg, o.theta0_deg, o.seed};

  json data;
  data["meta"] = {{"generated", UtcNow()},
                  {"policy", o.policy},
                  {"policy_origin", flown.origin},
                  {"psi0_deg", o.psi0_deg},
                  {"theta0_deg", o.theta0_deg},
                  {"seed", o.seed},
                  {"sensor_noise", o.noise == "on"},
                  {"gravity_m_s2", params.drop.gravity_m_s2},
                  {"height_m", params.drop.height_m},
                  {"hold_s", params.drop.hold_s},
                  {"kp_per_s", params.controller.kp_per_s},
                  {"kd", params.controller.kd},
                  {"action_levels_deg", params.controller.action_levels_deg},
                  {"three_version", src.libs["three_version"]}};
  data["model"] = BuildModelJson(params);
  std::vector<NamedPolicy> policies;
  policies.push_back(TryLoad("paper", "paper", params));
  policies.push_back(TryLoad("extended", "extended", params));
  const std::string flown_path = sim::PolicyPath(o.policy);
  const bool flown_is_default = flown_path == policies[0].path || flown_path == policies[1].path;
  if (!flown_is_default) {
    const size_t slash = o.policy.rfind('/');
    policies.push_back(TryLoad(slash == std::string::npos ? o.policy : o.policy.substr(slash + 1),
                               o.policy, params));
  }
  // The replay: the unlearned robot, the flown table, and the extended one beside them when it
  // exists and is not the flown one (flights[1] is always the flown table: Fig. 7 plots it).
  const sim::Policy* extended = policies[1].policy.get();
  const bool fly_extended = extended && flown_path != policies[1].path;
  {
    const long count = fly_extended ? 3 : 2;
    Progress progress("flights", count);
    data["flights"].push_back(RecordUnlearnedFlight(params, setup));
    progress.Update(1);
    data["flights"].push_back(
        RecordLearnedFlight(params, setup, flown, "learned: firmware flies " + o.policy));
    progress.Update(2);
    if (fly_extended) {
      data["flights"].push_back(
          RecordLearnedFlight(params, setup, *extended, "extended: firmware flies extended"));
      progress.Update(3);
    }
    progress.Finish();
  }
  // A replay that never touched the ground has no landing to show or compare: say so rather
  // than write a page of empty landings (drop.height_m, drop.gravity_m_s2 or drop.max_fall_s).
  for (const json& f : data["flights"]) {
    if (!f["landing"]["landed"].get<bool>()) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", params.drop.max_fall_s);
      throw std::runtime_error("the flight \"" + f["label"].get<std::string>() +
                               "\" never touched the ground within drop.max_fall_s = " + limit +
                               " s (" + common.robot_params_path + ")");
    }
  }

  for (const NamedPolicy& p : policies) {
    json unavailable = {{"name", p.name}, {"available", false}, {"reason", p.reason}};
    data["table"]["policies"].push_back(p.policy ? BuildGridJson(params, *p.policy, p.name, threads)
                                                 : unavailable);
    data["policy_maps"].push_back(p.policy ? BuildPolicyMapJson(*p.policy, p.name) : unavailable);
    data["learning"].push_back(p.policy ? LoadLearningJson(LearningCsvFor(p.path), p.name)
                                        : unavailable);
  }
  data["table"]["grid"] = GridJson();
  data["table"]["bounds"] = LoadBoundsJson(DirName(sim::PolicyPath("paper")) + "/bounds.json");
  data["sphere"] = LoadSphereJson(DirName(sim::PolicyPath("paper")) + "/sphere.json");

  ShortenPaths(&data, DirName(DirName(FELIS_REPORT_DIR)) + "/");

  std::string html = src.html;
  ReplaceOnce(&html, "@@FELIS_CSS@@", src.css);
  ReplaceOnce(&html, "@@FELIS_LIBS@@", ScriptSafeJson(src.libs));
  ReplaceOnce(&html, "@@FELIS_DATA@@", ScriptSafeJson(data));
  ReplaceOnce(&html, "@@FELIS_JS@@", src.js);

  MakeDirs(o.out_dir);
  const std::string path = o.out_dir + "/report.html", tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out || !out.write(html.data(), static_cast<std::streamsize>(html.size())) ||
        !out.flush()) {
      throw std::runtime_error(tmp + ": cannot write");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot write");
  const json& landing = data["flights"][1]["landing"];
  std::printf(
      "learned flight (%s) from psi0 = %.1f, theta0 = %.1f: psi = %.2f deg, theta = %.2f "
      "deg, tilt = %.2f deg, %s\n",
      o.policy.c_str(), o.psi0_deg, o.theta0_deg, landing["psi_deg"].get<double>(),
      landing["theta_deg"].get<double>(), landing["tilt_deg"].get<double>(),
      landing["on_feet"].get<bool>() ? "on its feet" : "not on its feet");
  std::printf("wrote %s (%.2f MB)\n", path.c_str(), static_cast<double>(html.size()) / 1e6);
  std::fflush(stdout);
  if (o.serve_port >= 0) ServeFile(path, o.serve_port);
  return 0;
}

}  // namespace

CommandAction AddDemoCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<DemoOptions>();
  app.add_option("--policy", o->policy, "table the learned robot flies: paper, extended or a file")
      ->capture_default_str();
  app.add_option("--out", o->out_dir, "directory for report.html")->capture_default_str();
  app.add_option("--serve", o->serve_port,
                 "then serve the page on 127.0.0.1:PORT (8321 without a value; 0 = any free port)")
      ->expected(0, 1)
      ->default_str("8321")
      ->check(CLI::Range(0, 65535));
  app.add_option("--psi0", o->psi0_deg, "initial roll of the replayed drop, deg")
      ->capture_default_str()
      ->check(CLI::Range(-180.0, 180.0));
  app.add_option("--theta0", o->theta0_deg, "initial pitch of the replayed drop, deg")
      ->capture_default_str()
      ->check(CLI::Range(-90.0, 90.0));
  app.add_option("--seed", o->seed, "seed of the replayed drop's IMU bias and noise")
      ->capture_default_str();
  app.add_option("--noise", o->noise,
                 "IMU noise and bias in every flight (off: an ideal IMU, the paper's simulator)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--threads", o->threads, "worker threads for the grid (default: all cores)")
      ->check(CLI::Range(1, 256));
  return [&common, o]() { return RunDemo(common, *o); };
}

}  // namespace felis::tools
