#include "tandem/app/run_output.hpp"

#include "tandem/app/offline_replay.hpp"
#include "tandem/app/run_folder.hpp"
#include "tandem/app/static_files.hpp"

namespace tandem::app {

std::filesystem::path start_run_folder(const RunOptions& o, const Scenario& s, const std::string& mjcf) {
  const std::filesystem::path folder = make_run_folder(o.runs_root, s.name);
  YAML::Emitter cfg;
  cfg << s.resolved();
  write_text_file(folder / "config.yaml", std::string("# resolved configuration of this run\n") + cfg.c_str() + "\n");
  if (!mjcf.empty()) write_text_file(folder / "model.xml", mjcf);
  return folder;
}

void write_summary(const RunResult& r) { write_text_file(r.folder / "summary.json", r.to_json().dump(2) + "\n"); }

namespace {

/// The 3-D replay of a run whose run.mcap has /capsules (app/offline_replay.hpp), or no section.
/// Without the page's files (npm packages not installed, a binary moved) a note says so.
ReportSection replay_section(const std::filesystem::path& folder) {
  const std::filesystem::path mcap = folder / "run.mcap";
  if (!std::filesystem::exists(mcap)) return {};
  const std::vector<std::string> frames = capsules_messages(mcap);
  if (frames.empty()) return {};
  // The files the live server serves: the page (web/) and the npm package three.
  const StaticRoots roots = default_static_roots();
  OfflineReplaySources sources{roots.web, {}};
  for (const auto& [name, dir] : roots.vendor)
    if (name == "three") sources.three = dir;
  const std::string heading = "3-D replay (run.mcap's /capsules, 50 Hz)";
  if (sources.three.empty() || !std::filesystem::exists(sources.three / "build/three.module.js") ||
      !std::filesystem::exists(sources.web / "scene3d.js"))
    return {heading,
            "Not written: three.js or the page's scripts were not found (three at '" +
                sources.three.string() + "', page at '" + sources.web.string() +
                "'; scripts/install-deps.sh installs the npm packages).",
            {}};
  ReportSection s{heading,
                  "The robot's link capsules (steel grey) and the person's body capsules, each "
                  "coloured by its clearance to the robot (red below D_s, amber below 2 D_s, "
                  "green above), with the closest segment. Drag to orbit, right-drag to pan, "
                  "wheel to zoom. Files: replay/ (three.js, the page's 3-D view, the frames).",
                  {}};
  s.html = write_offline_replay(folder, frames, sources);
  return s;
}

}  // namespace

void write_run_report(const RunResult& r, const std::string& intro, const std::string& files,
                      const std::vector<ReportSection>& sections) {
  std::vector<Metric> table;
  for (const auto& m : r.metrics) table.push_back({m.label, m.value, m.unit});
  std::string text = intro;
  text += r.passed() ? "\n\nAll checks passed." : "\n\nFailed checks:";
  for (const auto& f : r.failed_checks) text += "\n- " + f;
  std::vector<ReportSection> all = {{"Run", text + "\n\n" + files, {}}};
  if (const ReportSection replay = replay_section(r.folder); !replay.heading.empty())
    all.push_back(replay);
  all.insert(all.end(), sections.begin(), sections.end());
  write_report_html(r.folder / "report.html", render_report_html("Tandem run: " + r.scenario, table, all));
}

}  // namespace tandem::app
