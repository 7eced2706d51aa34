// lcm_sim: the ODE simulator without ROS, on LCM (DESIGN.md §2). See --help and README.md.
//
// Exit codes: 0 done (duration reached or Ctrl-C), 2 bad arguments or input files,
// 3 the simulation diverged, 1 anything else.
#include <poll.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/lcm/lcm_sim_bridge.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace {

constexpr const char* kDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";

const char* const kUsage = R"(usage: lcm_sim --world NAME|PATH [options]

The package's ODE simulator on LCM, without ROS: it drives the SGV from velocity commands, takes
load changes, and publishes its state, scan, wheel torques and power.

  --world NAME|PATH   a world of worlds/ (obstacle, corridor, warehouse) or a scenario.yaml path
  --config-dir DIR    read DIR/sgv.yaml and DIR/sim.yaml (default: the package's config/, or
                      $EDWA_CONFIG_DIR)
  --lcm-url URL       LCM provider (default udpm://239.255.76.67:7667?ttl=0: this machine only)
  --rate FACTOR       speed relative to real time: 1 = real time (default), 0 = as fast as possible
  --duration S        stop after S seconds of simulated time (default 0: run until Ctrl-C)
  --section NAME      start at this route section's start with its load set and obstacles
                      (default: the scenario's first section)
  --help              this text

Publishes (rates in simulated time):
  EDWA_STATE         edwa_lcm.sgv_state_t       50 Hz  ground truth, odometry, wheels, loaded mass
  EDWA_TORQUES       edwa_lcm.wheel_torques_t   50 Hz  applied and measured wheel torques
  EDWA_POWER         edwa_lcm.power_t           10 Hz  per-motor power, current, energy; battery
  EDWA_SCAN          edwa_lcm.laser_scan_t      each new scan (lidar.rate_hz, 10 Hz)
  EDWA_LOAD_CHANGED  edwa_lcm.load_changed_t    at start and after each accepted load set
Subscribes:
  EDWA_CMD_VEL       edwa_lcm.velocity_command_t  (v, omega); older than 0.5 s of sim time: stop
  EDWA_SET_LOADS     edwa_lcm.load_set_t          replace the load set (invalid: rejected)

Exit codes: 0 done, 2 bad arguments or files, 3 simulation diverged.
)";

struct Arguments {
  std::string world;
  std::string config_dir;
  std::string lcm_url = kDefaultUrl;
  double rate = 1.0;
  double duration_s = 0.0;
  std::string section;
  bool help = false;
};

double parseNumber(const std::string& option, const std::string& text, double lo, const std::string& expected) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value) || value < lo)
    throw edwa::InvalidInput(option, "'" + text + "'", expected);
  return value;
}

Arguments parseArguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    std::string option = argv[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = option.find('='); option.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = option.substr(eq + 1);
      option = option.substr(0, eq);
      has_value = true;
    }
    if (option == "--help" || option == "-h") {
      a.help = true;
      continue;
    }
    const bool known = option == "--world" || option == "--config-dir" || option == "--lcm-url" ||
                       option == "--rate" || option == "--duration" || option == "--section";
    if (!known) throw edwa::InvalidInput(option.rfind("--", 0) == 0 ? "unknown option " + option + " (see --help)"
                                                                    : "unexpected argument '" + option + "' (see --help)");
    if (!has_value) {
      if (i + 1 >= argc) throw edwa::InvalidInput(option + " needs a value (see --help)");
      value = argv[++i];
    }
    if (option == "--world") a.world = value;
    else if (option == "--config-dir") a.config_dir = value;
    else if (option == "--lcm-url") a.lcm_url = value;
    else if (option == "--section") a.section = value;
    else if (option == "--rate")
      a.rate = parseNumber(option, value, 0.0, "a finite factor >= 0 (1 = real time, 0 = as fast as possible)");
    else if (option == "--duration")
      a.duration_s = parseNumber(option, value, 0.0, "finite seconds of sim time >= 0 (0 = until Ctrl-C)");
  }
  if (!a.help && a.world.empty()) throw edwa::InvalidInput("--world is required: a world name or a scenario.yaml path (see --help)");
  if (!a.help && a.lcm_url.empty()) throw edwa::InvalidInput("--lcm-url", "''", "an LCM URL such as " + std::string(kDefaultUrl));
  return a;
}

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  Arguments args;
  try {
    args = parseArguments(argc, argv);
  } catch (const edwa::InvalidInput& err) {
    std::cerr << "lcm_sim: " << err.what() << std::endl;
    return 2;
  }
  if (args.help) {
    std::cout << kUsage;
    return 0;
  }

  // --- everything from files, validated once (exit 2 on any problem)
  edwa::SgvConfig sgv;
  edwa::Scenario scenario;
  std::unique_ptr<edwa::SgvSimulator> sim;
  std::size_t section_index = 0;
  try {
    const std::string sgv_path = args.config_dir.empty() ? edwa::defaultSgvConfigPath() : args.config_dir + "/sgv.yaml";
    const std::string sim_path = args.config_dir.empty() ? edwa::defaultSimConfigPath() : args.config_dir + "/sim.yaml";
    sgv = edwa::loadSgvConfig(sgv_path);
    const edwa::SimParams params = edwa::loadSimParams(sim_path);
    scenario = edwa::loadScenario(edwa::scenarioPath(args.world), sgv);
    if (!args.section.empty()) {
      std::string names;
      for (section_index = 0; section_index < scenario.sections.size(); ++section_index) {
        if (scenario.sections[section_index].name == args.section) break;
        names += (names.empty() ? "" : ", ") + scenario.sections[section_index].name;
      }
      if (section_index == scenario.sections.size())
        throw edwa::InvalidInput("--section", "'" + args.section + "'", "a section of " + scenario.path + ": " + names);
    }
    std::shared_ptr<const edwa::OccupancyMap> map;
    if (!scenario.map_path.empty())
      map = std::make_shared<const edwa::OccupancyMap>(edwa::OccupancyMap::load(scenario.map_path));
    if (map) edwa::requireFreePoses(scenario, *map, sgv.vehicle(scenario.vehicle));
    sim = std::make_unique<edwa::SgvSimulator>(sgv, params, sgv.vehicle(scenario.vehicle), map, scenario.obstacles);
  } catch (const std::exception& err) {  // InvalidInput names file, field and value; others are I/O
    std::cerr << "lcm_sim: " << err.what() << std::endl;
    return 2;
  }

  lcm::LCM lcm(args.lcm_url);
  if (!lcm.good()) {
    std::cerr << "lcm_sim: --lcm-url = '" << args.lcm_url << "': could not open it (expected an LCM URL such as "
              << kDefaultUrl << " or memq://; udpm:// needs a multicast route, e.g. ip route add 224.0.0.0/4 dev lo)"
              << std::endl;
    return 2;
  }

  try {
    edwa::LcmSimBridge bridge(lcm, *sim, sgv);
    const bool has_sections = !scenario.sections.empty();
    sim->reset(has_sections ? scenario.sectionStart(section_index) : scenario.start);
    const std::string section = has_sections ? scenario.sections[section_index].name : std::string();
    sim->setSection(section);
    bridge.setLoads(has_sections ? scenario.sections[section_index].loads : std::vector<edwa::BoxLoad>{},
                    "scenario " + scenario.name + (section.empty() ? "" : ", section " + section));

    std::cerr << "lcm_sim: world '" << scenario.name << "' (" << scenario.path << "), vehicle " << scenario.vehicle
              << ", section '" << section << "', " << sim->loads().size()
              << (sim->loads().size() == 1 ? " load (" : " loads (")
              << edwa::formatNumber(sim->loadedVehicle().inertial.mass_kg) << " kg in all), controller "
              << sim->controllerName() << "\nlcm_sim: LCM " << args.lcm_url << ", rate "
              << (args.rate > 0 ? edwa::formatNumber(args.rate) + "x real time" : std::string("as fast as possible"))
              << ", duration " << (args.duration_s > 0 ? edwa::formatNumber(args.duration_s) + " s" : std::string("until Ctrl-C"))
              << std::endl;

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const double step_s = sim->params().physics.step_s;
    const auto end_steps = static_cast<std::uint64_t>(std::llround(args.duration_s / step_s));
    pollfd lcm_fd{lcm.getFileno(), POLLIN, 0};
    const Clock::time_point wall_start = Clock::now();
    Clock::time_point pace_start = wall_start;
    double pace_sim_start = sim->time();

    bridge.publishAll();
    while (!g_stop && (end_steps == 0 || sim->stepCount() < end_steps)) {
      bridge.step();
      if (args.rate <= 0.0) continue;
      // Pace to the rate, handling messages while waiting rather than sleeping blind.
      const auto target = pace_start + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>((sim->time() - pace_sim_start) / args.rate));
      for (Clock::time_point now = Clock::now(); now < target && !g_stop; now = Clock::now()) {
        const double wait_s = seconds(target - now);
        const timespec timeout{static_cast<time_t>(wait_s), static_cast<long>(std::fmod(wait_s, 1.0) * 1e9)};
        if (ppoll(&lcm_fd, 1, &timeout, nullptr) > 0) bridge.handleIncoming();
      }
      // Far behind (a slow machine, a suspended process): drop the lag instead of racing to catch up.
      if (seconds(Clock::now() - target) > 0.5) {
        pace_start = Clock::now();
        pace_sim_start = sim->time();
      }
    }

    const double wall_s = seconds(Clock::now() - wall_start);
    const edwa::LcmSimBridge::Counters& n = bridge.counters();
    std::cerr << "lcm_sim: " << fixed(sim->time(), 3) << " s of sim time in " << fixed(wall_s, 3)
              << " s wall (real-time factor " << fixed(wall_s > 0 ? sim->time() / wall_s : 0.0, 2)
              << "); published " << n.state << " state, " << n.torques << " torques, " << n.power << " power, "
              << n.scan << " scan, " << n.load_changed << " load_changed; received " << n.commands << " commands ("
              << n.ignored_commands << " ignored), " << n.load_sets << " load sets (" << n.rejected_load_sets
              << " rejected); energy " << fixed(sim->power().total_energy_j, 1) << " J" << std::endl;
  } catch (const edwa::SimulationDiverged& err) {
    std::cerr << "lcm_sim: " << err.what() << std::endl;
    return 3;
  } catch (const edwa::InvalidInput& err) {
    std::cerr << "lcm_sim: " << err.what() << std::endl;
    return 2;
  } catch (const std::exception& err) {
    std::cerr << "lcm_sim: " << err.what() << std::endl;
    return 1;
  }
  return 0;
}
