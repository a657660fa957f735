#include "tandem/app/oscillation_study.hpp"

#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "tandem/app/anova.hpp"
#include "tandem/app/operator_population.hpp"
#include "tandem/app/progress_bar.hpp"
#include "tandem/app/report_html.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/svg_plot.hpp"
#include "tandem/interaction/oscillation_threshold.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::app {

namespace {

struct Measure {
  const char* key;
  const char* label;
  const char* unit;
  double (*get)(const GuidingMetrics&, double time_limit);
};

// Incomplete runs count at the time limit (the person gave up there).
const Measure kMeasures[] = {
    {"completion_time_s", "completion time", "s",
     [](const GuidingMetrics& m, double limit) { return m.completed ? m.completion_time : limit; }},
    {"zero_crossings", "velocity zero crossings", "", [](const GuidingMetrics& m, double) { return double(m.zero_crossings); }},
    {"force_rms", "force RMS", "N", [](const GuidingMetrics& m, double) { return m.force_rms; }},
    {"tracking_error_rms_mm", "tracking error RMS", "mm", [](const GuidingMetrics& m, double) { return 1e3 * m.tracking_error_rms; }},
    {"adaptations", "adaptations", "", [](const GuidingMetrics& m, double) { return double(m.adaptations); }},
    {"max_inertia", "max inertia", "kg", [](const GuidingMetrics& m, double) { return m.max_inertia; }},
};

Scenario load(const char* file) { return load_scenario(model::data_dir() / "scenarios" / file); }

/// Control mode of the thesis applied to a scenario.
Scenario with_mode(Scenario s, int mode, double eps) {
  auto& st = s.guiding.controller.stability;
  if (mode == 3) {
    st.method = "none";
    s.guiding.controller.admittance.inertia << 8, 8, 8, 0.25, 0.25, 0.25;
    s.guiding.controller.admittance.damping << 32, 32, 32, 1.0, 1.0, 1.0;
  } else {
    st.method = "passive";
    st.index.threshold = mode == 1 ? eps : 0.5 * eps;
  }
  return s;
}

/// A run of the adaptive modes that failed: its trace (every 5 ms) goes to `file`, and one line
/// says what the loop did before the fault (is it the energy budget?).
std::string failed_run_trace(const GuidingRun& run, const std::filesystem::path& file, double eps) {
  std::ofstream f(file);
  f << "t,force_norm,velocity,psi,detected,inertia,tank_energy,arm_stiffness\n";
  for (std::size_t i = 0; i < run.t.size(); i += 5)
    f << fmt::format("{:.3f},{:.4f},{:.5f},{:.5f},{},{:.4f},{:.5f},{:.1f}\n", run.t[i], run.force_norm[i], run.velocity[i], run.psi[i],
                     run.detected[i], run.inertia[i], run.tank[i], run.stiffness[i]);
  const auto& m = run.metrics;
  const double tf = m.first_fault_time >= 0 ? m.first_fault_time : (run.t.empty() ? 0.0 : run.t.back());
  double psi_max = 0, force_max = 0, tank_min = 1e300, stiff_max = 0;
  for (std::size_t i = 0; i < run.t.size() && run.t[i] <= tf + 1e-9; ++i) {
    tank_min = std::min(tank_min, run.tank[i]);
    if (run.t[i] < tf - 1.0) continue;
    psi_max = std::max(psi_max, run.psi[i]);
    force_max = std::max(force_max, run.force_norm[i]);
    stiff_max = std::max(stiff_max, run.stiffness[i]);
  }
  int before = 0;
  double longest = 0;
  for (const auto& e : m.episodes)
    if (e.onset < tf) {
      ++before;
      longest = std::max(longest, std::min(e.end, tf) - e.onset);
    }
  return fmt::format("{}{}; in the last 1 s: max psi {:.3g} (eps {:.3g}), max |F| {:.3g} N, arm stiffness up to {:.0f} N/m; "
                     "{} adaptations, M up to {:.2f} kg, tank never below {:.3f} J; {} oscillation episodes before (longest {:.2f} s)",
                     m.first_faults.empty() ? "not completed" : m.first_faults,
                     m.first_trip.empty() ? "" : " (" + m.first_trip + ")", psi_max, eps, force_max, stiff_max,
                     m.adaptations, m.max_inertia, tank_min, before, longest);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0;
}

}  // namespace

StudyResult run_oscillation_study(const StudyOptions& o) {
  if (o.operators < 3 || o.operators > 1000)
    throw ConfigError("--operators", "operators", std::to_string(o.operators), "an integer in [3, 1000]");
  StudyResult result;
  const Scenario laser = load("oscillation-laser.yaml");
  const Scenario brushing = load("oscillation-brushing.yaml");
  const Scenario push = load("oscillation-push.yaml");

  // 1. ε from 60 s of relaxed guiding with the study's three-DOF admittance (sec. 3.3.3).
  {
    Scenario t = load("oscillation-tuning-log.yaml");
    t.guiding.controller.admittance = laser.guiding.controller.admittance;
    t.guiding.task.push_axis = Vec3(1, 1, 0);
    t.guiding.task.push_amplitude = 0.1;
    const GuidingRun run = simulate_guiding(t);
    std::vector<double> psi;
    for (std::size_t i = 0; i < run.t.size(); ++i)
      if (run.t[i] > 1.0) psi.push_back(run.psi[i]);
    const interaction::ThresholdFit fit = interaction::fit_threshold(psi, 1.0 / t.controller_rate, {});
    if (!fit.valid) throw std::runtime_error("study: the tuning log is not valid for tuning: " + fit.reason);
    result.threshold = fit.threshold;
  }

  // 2.-4. The population in every mode of both tasks.
  const auto people = make_population(o.operators, o.seed);
  result.folder = make_run_folder(o.runs_root, "study-oscillations");
  std::filesystem::create_directories(result.folder / "failed_runs");
  std::vector<std::string> failures;  // the adaptive modes' failed runs, with what the loop did
  const auto run_one = [&](const Scenario& sc, int op, const char* task, int mode) {
    const GuidingRun g = simulate_guiding(sc);
    const double eps = sc.guiding.controller.stability.index.threshold;
    if (mode != 3 && (!g.metrics.completed || g.metrics.fault_events > 0)) {
      const std::string name = fmt::format("{}-op{:02d}-mode{}.csv", task, op, mode);
      failures.push_back(fmt::format("{} operator {} mode {}: {} (failed_runs/{})", task, op, mode,
                                     failed_run_trace(g, result.folder / "failed_runs" / name, eps), name));
    }
    result.runs.push_back({op, task, mode, g.metrics});
  };
  const int total = o.operators * 5 + 5;
  ProgressBar bar("study oscillations", o.progress);
  int done = 0;
  for (const auto& op : people) {
    for (int mode : {1, 2, 3}) {
      run_one(with_mode(with_operator(laser, op), mode, result.threshold), op.id, "laser_tracking", mode);
      bar.update(double(++done) / total);
    }
    for (int mode : {1, 3}) {
      run_one(with_mode(with_operator(brushing, op), mode, result.threshold), op.id, "brushing", mode);
      bar.update(double(++done) / total);
    }
  }
  // 5. The three methods (and none) on the push operator; the passive one with both tank draws.
  std::vector<std::pair<std::string, GuidingRun>> comparison;
  for (const char* method : {"none", "passive", "passive_worst_case", "vibration_index", "fft_index"}) {
    Scenario s = push;
    const std::string name = method;
    s.guiding.controller.stability.method = name.rfind("passive", 0) == 0 ? "passive" : name;
    s.guiding.controller.stability.adaptation.tank_draw = name == "passive_worst_case" ? "worst_case" : "actual";
    comparison.emplace_back(method, simulate_guiding(s));
    bar.update(double(++done) / total);
  }
  bar.finish();

  // Tables.
  std::ofstream csv(result.folder / "study.csv");
  csv << "operator,task,mode,completed,completion_time_s,zero_crossings,force_rms,tracking_error_rms_mm,adaptations,"
         "max_inertia,min_tank_energy,fault_events,first_faults,passivity_violations,passivity_worst_margin_j,"
         "tank_limited_draws,scaled_steps,tank_book_errors,first_passivity_violation_s,follow_limited_periods,"
         "last_follow_limited_before_violation_s\n";
  for (const auto& r : result.runs) {
    const auto& m = r.metrics;
    csv << fmt::format("{},{},{},{},{:.4f},{},{:.4f},{:.4f},{},{:.4f},{:.4f},{},\"{}\",{},{:.6g},{},{},{},{:.3f},{},{:.3f}\n", r.op, r.task, r.mode,
                       m.completed ? 1 : 0, m.completion_time, m.zero_crossings, m.force_rms, 1e3 * m.tracking_error_rms,
                       m.adaptations, m.max_inertia, m.min_tank_energy, m.fault_events, m.first_faults,
                       m.passivity_violations, m.passivity_worst_margin, m.limited_draws, m.scaled_steps, m.book_errors,
                       m.first_passivity_violation, m.follow_limited_periods, m.last_follow_limited_before_violation);
  }
  std::string& out = result.table;
  out += fmt::format("Simulated user study, thesis sec. 3.5.1-3.5.2: {} operators (seed {}), KUKA LWR 4+ cell\n",
                     o.operators, o.seed);
  out += fmt::format("threshold tuned (sec. 3.3.3, alpha 0.9999) on 60 s of relaxed 3-DOF guiding: {:.4f}\n", result.threshold);
  out += "modes: 1 passive adaptation (tuned threshold), 2 passive (threshold / 2), 3 fixed M = 8 kg, D = 32 Ns/m\n";
  nlohmann::json anova_json = nlohmann::json::object();
  nlohmann::json runs_json = nlohmann::json::object();  // per task and mode: failed runs and the issue-16 checks
  std::ofstream anova_csv(result.folder / "anova.csv");
  anova_csv << "task,measure,p_mode,p_operators,f_mode,f_operators\n";
  const double limit_laser = laser.duration, limit_brushing = brushing.duration;
  for (const std::string task : {"laser_tracking", "brushing"}) {
    const std::vector<int> modes = task == "brushing" ? std::vector<int>{1, 3} : std::vector<int>{1, 2, 3};
    const double limit = task == "brushing" ? limit_brushing : limit_laser;
    out += fmt::format("\n{}\n{:<26}", task, "measure");
    for (int m : modes) out += fmt::format("{:>20}", fmt::format("mode {}", m));
    out += fmt::format("{:>10}{:>10}\n", "p(mode)", "p(oper.)");
    std::vector<BoxPlotSpec> boxes;
    for (const auto& ms : kMeasures) {
      if (task == "brushing" && std::string(ms.key) == "tracking_error_rms_mm") continue;
      std::vector<std::vector<double>> y(people.size(), std::vector<double>(modes.size()));
      std::vector<std::vector<double>> by_mode(modes.size());
      for (const auto& r : result.runs) {
        if (r.task != task) continue;
        const auto col = static_cast<std::size_t>(std::find(modes.begin(), modes.end(), r.mode) - modes.begin());
        const double v = ms.get(r.metrics, limit);
        y[static_cast<std::size_t>(r.op - 1)][col] = v;
        by_mode[col].push_back(v);
      }
      const std::string label = fmt::format("{}{}", ms.label, *ms.unit ? fmt::format(" [{}]", ms.unit) : "");
      out += fmt::format("{:<26}", label);
      for (const auto& v : by_mode) out += fmt::format("{:>20}", fmt::format("{:.3g} ± {:.2g}", mean(v), stddev(v)));
      TwoWayAnova a = two_way_anova(y);
      out += fmt::format("{:>10.3g}{:>10.3g}\n", a.p_cols, a.p_rows);
      anova_json[task][ms.key] = {{"p_mode", a.p_cols}, {"p_operators", a.p_rows}, {"f_mode", a.f_cols}, {"f_operators", a.f_rows}};
      anova_csv << fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g}\n", task, ms.key, a.p_cols, a.p_rows, a.f_cols, a.f_rows);
      BoxPlotSpec b{fmt::format("{}: {}", task, ms.label), label, {}};
      for (std::size_t c = 0; c < modes.size(); ++c) b.groups.push_back({fmt::format("mode {}", modes[c]), by_mode[c]});
      boxes.push_back(b);
    }
    int incomplete = 0, faults = 0;
    double min_tank = 1e9;
    std::map<int, int> failed, nonpassive, limited, scaled;
    for (const auto& r : result.runs)
      if (r.task == task) {
        incomplete += !r.metrics.completed;
        faults += r.metrics.fault_events > 0;
        failed[r.mode] += !r.metrics.completed || r.metrics.fault_events > 0;
        nonpassive[r.mode] += r.metrics.passivity_violations > 0;
        limited[r.mode] += r.metrics.limited_draws > 0;
        scaled[r.mode] += r.metrics.scaled_steps > 0;
        if (r.mode != 3) min_tank = std::min(min_tank, r.metrics.min_tank_energy - r.metrics.tank_floor);
      }
    out += fmt::format("runs not completed within the time limit: {}; runs with a controller fault: {}; lowest tank "
                       "energy above delta (passive modes): {:.4f} J\n",
                       incomplete, faults, min_tank);
    out += "per mode, runs failed (fault or not completed) / violating eq. 3.24 in any period / with a limited tank "
           "draw / with a scaled step:";
    for (int m : modes) out += fmt::format("  mode {}: {}/{}/{}/{}", m, failed[m], nonpassive[m], limited[m], scaled[m]);
    out += "\n";
    for (int m : modes) {
      runs_json[task][std::to_string(m)] = {{"failed", failed[m]}, {"passivity_violating", nonpassive[m]},
                                            {"limited_draws", limited[m]}, {"scaled_steps", scaled[m]}};
    }
    write_svg(result.folder / fmt::format("boxplots_{}.svg", task == "brushing" ? "brushing" : "laser"),
              render_svg_boxplots(boxes));
  }

  out += fmt::format("\nfailed runs of the adaptive modes (1, 2): {}\n", failures.size());
  for (const auto& f : failures) out += "  " + f + "\n";

  // Thesis tables 3.2 and 3.4, KUKA LWR 4+ row (p-values of the two-way ANOVA; "<0.001" and
  // "0" printed as 0.001 and 0, i.e. upper bounds).
  struct ThesisP {
    const char* task;
    const char* key;
    const char* label;
    const char* p_mode;
    const char* p_users;
  };
  const ThesisP kThesis[] = {
      {"laser_tracking", "completion_time_s", "time", "0.203", "0"},
      {"laser_tracking", "zero_crossings", "zero crossings", "0.345", "<0.001"},
      {"laser_tracking", "force_rms", "force RMS", "0", "0.097"},
      {"laser_tracking", "tracking_error_rms_mm", "tracking error RMS", "0.297", "0.2565"},
      {"brushing", "completion_time_s", "time", "0.009", "0.043"},
      {"brushing", "zero_crossings", "zero crossings", "0.232", "0.314"},
      {"brushing", "force_rms", "force RMS", "0.361", "<0.001"},
  };
  out += "\nthesis tables 3.2 (laser, modes 1-3) and 3.4 (brushing, modes 1 and 3), KUKA LWR 4+, vs this study\n";
  out += fmt::format("{:<16}{:<20}{:>14}{:>12}{:>16}{:>12}\n", "task", "measure", "thesis p(mode)", "ours", "thesis p(users)", "ours");
  for (const auto& t : kThesis) {
    const auto& a = anova_json[t.task][t.key];
    out += fmt::format("{:<16}{:<20}{:>14}{:>12.3g}{:>16}{:>12.3g}\n", t.task, t.label, t.p_mode,
                       a["p_mode"].get<double>(), t.p_users, a["p_operators"].get<double>());
  }

  out += "\nmethod comparison on one operator (scenarios/oscillation-push.yaml, 1 DOF, m(0) 0.5 kg, d(0) 5 Ns/m)\n";
  out += fmt::format("{:<20}{:>12}{:>12}{:>16}{:>12}{:>14}{:>14}{:>12}\n", "method", "adaptations", "max M [kg]",
                     "longest osc [s]", "force RMS", "first det [s]", "min tank [J]", "eq. 3.24");
  std::ofstream cmp(result.folder / "comparison.csv");
  cmp << "method,adaptations,max_inertia,longest_oscillation_s,force_rms,first_detection_s,min_tank_energy,"
         "passivity_violations,passivity_worst_margin_j\n";
  std::vector<PlotSpec> panels(2);
  panels[0] = {"TCP velocity, one operator, four methods (1 DOF)", "time [s]", "velocity [m/s]", {}, {}};
  panels[1] = {"Admittance inertia", "time [s]", "inertia [kg]", {}, {}};
  nlohmann::json cmp_json = nlohmann::json::object();
  for (const auto& [method, run] : comparison) {
    double longest = 0;
    for (const auto& e : run.metrics.episodes) longest = std::max(longest, e.end - e.onset);
    const auto& rm = run.metrics;
    const std::string passive_text = rm.passivity_violations == 0 ? "holds" : fmt::format("{} viol.", rm.passivity_violations);
    out += fmt::format("{:<20}{:>12}{:>12.3f}{:>16.3f}{:>12.3f}{:>14.3f}{:>14.3f}{:>12}\n", method, rm.adaptations,
                       rm.max_inertia, longest, rm.force_rms, rm.first_detection, rm.min_tank_energy, passive_text);
    cmp << fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.6g}\n", method, rm.adaptations, rm.max_inertia,
                       longest, rm.force_rms, rm.first_detection, rm.min_tank_energy, rm.passivity_violations,
                       rm.passivity_worst_margin);
    cmp_json[method] = {{"adaptations", rm.adaptations}, {"max_inertia", rm.max_inertia},
                        {"longest_oscillation_s", longest}, {"force_rms", rm.force_rms},
                        {"first_detection_s", rm.first_detection}, {"min_tank_energy", rm.min_tank_energy},
                        {"passivity_violations", rm.passivity_violations}};
    panels[0].series.push_back({method, run.t, run.velocity});
    panels[1].series.push_back({method, run.t, run.inertia});
  }
  write_svg(result.folder / "comparison.svg", render_svg_stack(panels));

  result.summary = {{"operators", o.operators}, {"seed", o.seed}, {"threshold", result.threshold},
                    {"anova", anova_json}, {"runs_per_mode", runs_json}, {"comparison", cmp_json}, {"run_folder", result.folder.string()}};
  write_text_file(result.folder / "summary.json", result.summary.dump(2) + "\n");
  write_report_html(result.folder / "report.html",
                    render_report_html("Tandem study: oscillations (thesis ch. 3)", {},
                                       {{"Study", out, {}},
                                        {"Laser tracking", "Boxplots per control mode (sec. 3.5.1).", {"boxplots_laser.svg"}},
                                        {"Brushing", "Boxplots per control mode (sec. 3.5.2).", {"boxplots_brushing.svg"}},
                                        {"Comparison", "The three methods and none on the same operator (sec. 3.5.3).", {"comparison.svg"}}}));
  return result;
}

}  // namespace tandem::app
