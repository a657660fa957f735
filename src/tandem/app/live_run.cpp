#include "tandem/app/live_run.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/live_server.hpp"
#include "tandem/app/log_channels.hpp"
#include "tandem/core/config.hpp"
#include "tandem/runtime/jitter_histogram.hpp"

namespace tandem::app {

LiveRunResult run_live(const Scenario& s, RunOptions o, const LiveRunOptions& l) {
  const bool safety = s.type == "safety";
  if (!safety && s.type != "cartesian_tracking" && s.type != "walkthrough" && s.type != "coaching")
    throw ConfigError(s.source_file.string(), "type", s.type,
                      "safety, cartesian_tracking, walkthrough or coaching for --live (the others "
                      "stream through run.mcap and `tandem serve --replay`)");
  if (!(l.pace > 0.0))
    throw ConfigError("command line", "--live-pace", fmt::format("{}", l.pace), "> 0");
  LiveServerOptions so;
  so.bind = l.bind;
  so.port = l.port;
  so.roots = default_static_roots();
  so.metadata = {{"tandem.mode", "live"}, {"tandem.scenario", s.name}};
  so.keep_tap_times = !l.tap_times_csv.empty();
  LiveServer server(so);
  // The run's channels (its run.mcap's), advertised now so that clients subscribe before the
  // first message instead of missing it; a signals run's /plot/signals (its schema names the
  // recorder's columns) and /plot/interaction (if it has one) when the run starts.
  const std::vector<Topic> topics = safety ? std::vector<Topic>{Topic::scene, Topic::tf, Topic::capsules,
                                                                Topic::safety_plot, Topic::events}
                                           : std::vector<Topic>{Topic::scene, Topic::tf, Topic::capsules};
  for (const Topic t : topics) server.add_channel(log_channel(t));
  std::cout << listening_line(server, l.json, "the live run of " + s.name) << std::endl;
  if (l.wait_clients > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    while (server.subscribed() < static_cast<std::size_t>(l.wait_clients) &&
           std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(l.wait_timeout_s))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  runtime::JitterHistogram lateness(1'000, 100'000);  // 1 us bins up to 100 ms
  long overruns = 0;
  o.live = &server;
  o.live_pace = l.pace;
  o.live_lateness = &lateness;
  o.live_overruns = &overruns;
  LiveRunResult r;
  r.run = run_scenario(s, o);
  // Let the io thread send what is queued (a stalled client keeps its bound, not this wait).
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  if (!l.tap_times_csv.empty()) {
    std::ofstream csv(l.tap_times_csv);
    csv << "channel,log_time_ns,wall_ns\n";
    for (const TapTime& t : server.tap_times())
      csv << t.channel << ',' << t.log_time_ns << ',' << t.wall_ns << '\n';
    if (!csv) throw std::runtime_error("cannot write " + l.tap_times_csv.string());
  }
  nlohmann::json j = nlohmann::json::parse(live_stats_json(server));
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  j["live"] = {{"pace", l.pace},
               {"steps_on_time", lateness.count()},
               {"overruns", overruns},
               {"lateness_p50_us", us(lateness.quantile(0.5))},
               {"lateness_p99_us", us(lateness.quantile(0.99))},
               {"lateness_max_us", us(lateness.max())}};
  r.stats_json = j.dump();
  return r;
}

}  // namespace tandem::app
