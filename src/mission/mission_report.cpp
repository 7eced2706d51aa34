#include "energy_dwa_local_planner/mission/mission_report.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

std::string jsonQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

MissionReportWriter::MissionReportWriter(const std::string& stem, const Scenario& scenario, double energy_scale,
                                         int repeat, const std::string& power_model)
    : stem_(stem), scenario_(scenario), trace_(stem + "_trace.csv") {
  if (!trace_) throw InvalidInput("report stem", "'" + stem + "'", "a path in a writable folder");
  trace_ << "variant,section,t_s,x_m,y_m,v_mps,omega_rps,power_right_w,power_left_w\n";
  js_ << "{\n  \"world\": " << jsonQuoted(scenario.name) << ",\n  \"energy_scale\": " << energy_scale
      << ",\n  \"repeat\": " << repeat << ",\n  \"power_model\": " << jsonQuoted(power_model) << ",\n  \"runs\": [\n";
}

void MissionReportWriter::add(const MissionResult& m, bool with_trace) {
  const MissionVariant& v = m.variant;
  if (with_trace)
    for (const TraceSample& t : m.trace)
      trace_ << v.name << ',' << scenario_.sections.at(static_cast<std::size_t>(t.section)).name << ',' << t.t << ','
             << t.x << ',' << t.y << ',' << t.v << ',' << t.w << ',' << t.p_right << ',' << t.p_left << '\n';
  js_ << (first_run_ ? "" : ",\n") << "    {\"variant\": " << jsonQuoted(v.name) << ", \"energy_scale\": " << v.energy_scale
      << ", \"predictor\": " << jsonQuoted(toString(v.predictor)) << ", \"load\": " << jsonQuoted(toString(v.load))
      << ", \"seed\": " << m.seed << ", \"wall_s\": " << m.wall_s << ", \"planner_cycle_median_ms\": "
      << m.planner_cycle_median_ms << ",\n     \"sections\": [";
  first_run_ = false;
  for (std::size_t k = 0; k < m.sections.size(); ++k) {
    const SectionResult& r = m.sections[k];
    js_ << (k ? ",\n" : "\n") << "       {\"section\": " << jsonQuoted(r.name) << ", \"from\": " << jsonQuoted(r.from)
        << ", \"to\": " << jsonQuoted(r.to) << ", \"total_mass_kg\": " << r.total_mass_kg
        << ", \"load_com_x_m\": " << r.load_com_x_m << ", \"load_com_y_m\": " << r.load_com_y_m
        << ", \"real_com_x_m\": " << r.real_com_x_m << ", \"real_com_y_m\": " << r.real_com_y_m
        << ", \"est_mass_kg\": " << r.est_mass_kg << ", \"est_com_x_m\": " << r.est_com_x_m
        << ", \"est_com_y_m\": " << r.est_com_y_m << ", \"est_quality\": " << jsonQuoted(r.est_quality)
        << ", \"est_time_s\": " << r.est_time_s << ", \"time_s\": " << r.time_s << ", \"distance_m\": " << r.distance_m
        << ", \"route_length_m\": " << r.route_length_m << ", \"energy_j\": " << r.energy_j
        << ", \"energy_right_j\": " << r.energy_right_j << ", \"energy_left_j\": " << r.energy_left_j
        << ", \"dod_end\": " << r.dod_end << ", \"collisions\": " << r.collisions
        << ", \"success\": " << (r.success ? "true" : "false") << ", \"reason\": " << jsonQuoted(r.reason) << "}";
  }
  js_ << "]}";
}

void MissionReportWriter::close(double wall_s) {
  js_ << "\n  ],\n  \"wall_s\": " << wall_s << "\n}\n";
  std::ofstream out(stem_ + ".json");
  out << js_.str();
  if (!out) throw InvalidInput("report stem", "'" + stem_ + "'", "a path in a writable folder");
  trace_.flush();
}

}  // namespace edwa
