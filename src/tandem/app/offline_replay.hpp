#pragma once
/// report.html's 3-D replay, offline: the run's /capsules frames (from its run.mcap) and the
/// page's own 3-D view (web/scene3d.js) with three.js, written into <run folder>/replay/ as
/// classic scripts, so a browser shows the replay from file:// (no server, no network; module
/// imports across files are blocked there). Not real-time: after the run.

#include <filesystem>
#include <string>
#include <vector>

namespace tandem::app {

/// Where the replay's scripts come from: the page's web/ folder (scene3d.js, report_replay.js)
/// and the npm package three (build/three.core.js, build/three.module.js,
/// examples/jsm/controls/OrbitControls.js).
struct OfflineReplaySources {
  std::filesystem::path web;
  std::filesystem::path three;
};

/// three.js's two ES module files and OrbitControls as one classic script that defines the
/// global THREE (with THREE.OrbitControls): each module's body in its own function scope, its
/// imports passed in, its exports returned. Throws std::runtime_error naming the file when one
/// is missing or its import/export statements are not the single-statement form of three's
/// builds.
std::string classic_three_script(const std::filesystem::path& three_dir);

/// The /capsules messages (docs/live-view.md, JSON) as a classic script setting
/// window.TANDEM_REPLAY = {"d_s", "robot": [names], "people": [[names]], "frames": [[t,
/// robot, people, valid, closest], ...]}: per frame the robot's capsules as a flat list of
/// a, b, radius (7 numbers each), each person's the same, the people's valid flags (1/0) and
/// the closest segment (robot point, person point, distance; [] when none). Positions and radii
/// to 0.1 mm, t to 1 ms. Throws std::runtime_error on a message that is not a /capsules object.
std::string replay_data_script(const std::vector<std::string>& capsules_messages);

/// The /capsules messages of a run.mcap, in log-time order (empty when it has no /capsules).
std::vector<std::string> capsules_messages(const std::filesystem::path& mcap_file);

/// Writes <folder>/replay/ (three.js, scene3d.js, report_replay.js, data.js) for these frames
/// and returns the report section's markup (a container and the script tags). Returns "" when
/// there are no frames. Throws std::runtime_error when a source file is missing or a file
/// cannot be written.
std::string write_offline_replay(const std::filesystem::path& folder,
                                 const std::vector<std::string>& capsules_messages,
                                 const OfflineReplaySources& sources);

}  // namespace tandem::app
