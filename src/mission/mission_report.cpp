#include "energy_dwa_local_planner/mission/mission_report.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"

#include <sstream>

namespace edwa {

void writeEnergyBreakdown(JsonWriter& js, const EnergyBreakdown& b) {
  js.beginObject()
      .field("itemised", b.itemised)
      .field("total_j", b.total_j)
      .field("idle_j", b.idle_j.sum())
      .field("copper_j", b.copper_j.sum())
      .field("drivetrain_j", b.drivetrain_j.sum())
      .field("wheel_rolling_j", b.wheel_rolling_j.sum())
      .field("caster_rolling_j", b.caster_rolling_j)
      .field("braking_j", b.braking_j.sum())
      .field("kinetic_j", b.kinetic_j)
      .field("residual_j", b.residual_j)
      .field("turning_j", b.turning_j)
      .field("shaft_work_j", b.shaft_work_j.sum());
  const auto motor = [&](const char* name, double WheelPair::*side) {
    js.key(name)
        .beginObject()
        .field("electrical_j", b.electrical_j.*side)
        .field("idle_j", b.idle_j.*side)
        .field("copper_j", b.copper_j.*side)
        .field("braking_j", b.braking_j.*side)
        .field("shaft_work_j", b.shaft_work_j.*side)
        .field("drivetrain_j", b.drivetrain_j.*side)
        .field("wheel_rolling_j", b.wheel_rolling_j.*side)
        .endObject();
  };
  motor("right", &WheelPair::right);
  motor("left", &WheelPair::left);
  js.endObject();
}

MissionReportWriter::MissionReportWriter(const std::string& stem, const Scenario& scenario, double energy_scale,
                                         int repeat, const std::string& power_model,
                                         const std::vector<std::string>& planner_overrides)
    : stem_(stem), scenario_(scenario), trace_(stem + "_trace.csv") {
  if (!trace_) throw InvalidInput("report stem", "'" + stem + "'", "a path in a writable folder");
  trace_ << "variant,section,t_s,x_m,y_m,v_mps,omega_rps,power_right_w,power_left_w\n";
  js_.beginObject()
      .field("world", scenario.name)
      .field("energy_scale", energy_scale)
      .field("repeat", repeat)
      .field("power_model", power_model)
      .key("planner_overrides")
      .beginArray();
  for (const std::string& o : planner_overrides) js_.value(o);
  js_.endArray().key("runs").beginArray();
}

void MissionReportWriter::add(const MissionResult& m, bool with_trace) {
  addRendered(renderRun(m), with_trace ? renderTrace(m, scenario_) : std::string());
}

std::string MissionReportWriter::renderTrace(const MissionResult& m, const Scenario& scenario) {
  std::ostringstream trace;
  for (const TraceSample& t : m.trace)
    trace << m.variant.name << ',' << scenario.sections.at(static_cast<std::size_t>(t.section)).name << ',' << t.t << ','
          << t.x << ',' << t.y << ',' << t.v << ',' << t.w << ',' << t.p_right << ',' << t.p_left << '\n';
  return trace.str();
}

void MissionReportWriter::addRendered(const std::string& run_record, const std::string& trace_lines) {
  trace_ << trace_lines;
  js_.raw(run_record);
}

std::string MissionReportWriter::renderRun(const MissionResult& m) {
  const MissionVariant& v = m.variant;
  JsonWriter js(2);  // a record of "runs" (in the top object)
  js.beginObject()
      .field("variant", v.name)
      .field("energy_scale", v.energy_scale)
      .field("predictor", toString(v.predictor))
      .field("load", toString(v.load))
      .field("seed", m.seed)
      .field("wall_s", m.wall_s)
      .field("planner_cycle_median_ms", m.planner_cycle_median_ms)
      .key("sections")
      .beginArray();
  for (const SectionResult& r : m.sections) {
    js.beginObject()
        .field("section", r.name)
        .field("from", r.from)
        .field("to", r.to)
        .field("total_mass_kg", r.total_mass_kg)
        .field("load_com_x_m", r.load_com_x_m)
        .field("load_com_y_m", r.load_com_y_m)
        .field("real_com_x_m", r.real_com_x_m)
        .field("real_com_y_m", r.real_com_y_m)
        .field("est_mass_kg", r.est_mass_kg)
        .field("est_com_x_m", r.est_com_x_m)
        .field("est_com_y_m", r.est_com_y_m)
        .field("est_quality", r.est_quality)
        .field("est_time_s", r.est_time_s)
        .field("time_s", r.time_s)
        .field("distance_m", r.distance_m)
        .field("route_length_m", r.route_length_m)
        .field("energy_j", r.energy_j)
        .field("energy_right_j", r.energy_right_j)
        .field("energy_left_j", r.energy_left_j)
        .key("breakdown");
    writeEnergyBreakdown(js, r.breakdown);
    js.key("peaks")
        .beginObject()
        .field("v_mps", r.peaks.v_mps)
        .field("omega_rps", r.peaks.omega_rps)
        .field("odom_v_mps", r.peaks.odom_v_mps)
        .field("odom_omega_rps", r.peaks.odom_omega_rps)
        .field("command_v_mps", r.peaks.command_v_mps)
        .field("command_omega_rps", r.peaks.command_omega_rps)
        .endObject();
    js.field("dod_end", r.dod_end)
        .field("collisions", r.collisions)
        .field("success", r.success)
        .field("reason", r.reason)
        .endObject();
  }
  js.endArray().endObject();
  return js.text();
}

void MissionReportWriter::close(double wall_s, const std::string& machine, int jobs) {
  js_.endArray().field("wall_s", wall_s);
  if (!machine.empty()) js_.field("machine", machine).field("jobs", jobs);
  js_.endObject();
  writeTextFile(stem_ + ".json", js_.text(), "report stem");
  trace_.flush();
  if (!trace_) throw InvalidInput("report stem", "'" + stem_ + "'", "a completed write of its _trace.csv (disk full?)");
}

}  // namespace edwa
