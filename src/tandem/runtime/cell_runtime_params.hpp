#pragma once
/// The runtime's part of a scenario's `cell:` section, `cell.runtime`, composed of the parts'
/// own visit(): the real-time executor, the RSI link (the sensor side, RsiDriver) and the
/// loopback RSI controller of the tests (`tandem fake-controller rsi <scenario>`). One section,
/// read and checked like every other (file:line, key, allowed values; exit 2), written back
/// into the run folder's config.yaml. Command-line options given explicitly win over it.
///
///   cell:
///     seed: 1
///     runtime:
///       executor: {watchdog_margin: 0, lock_memory: true, fifo_priority: 80}
///       supervisor: {late_reads_to_fault: 3}
///       rsi: {period: 0.004, timeout: 0.1}
///       fake_rsi: {latency: 0.001, jitter: 0.0005, loss: 0, late_limit: 10, holdon: 1}

#include <string>

#include "tandem/core/config.hpp"
#include "tandem/runtime/realtime_executor.hpp"
#include "tandem/runtime/rsi_driver.hpp"
#include "tandem/runtime/rsi_fake_controller.hpp"
#include "tandem/runtime/supervisor.hpp"

namespace tandem::runtime {

struct CellRuntimeParams {
  /// watchdog_margin 0 on an RSI run: the RSI timeout (the controller enforces the answer
  /// deadline itself, with its late limit).
  RealtimeExecutorParams executor;
  SupervisorParams supervisor;  ///< velocity_limit: the robot model's
  RsiDriverParams rsi;
  RsiFakeControllerParams fake_rsi;

  template <class V>
  void visit(V& v) {
    v.section("executor", executor);
    v.section("supervisor", supervisor);
    v.section("rsi", rsi);
    v.section("fake_rsi", fake_rsi);
  }

  /// The checks the ranges of visit() cannot state (the RSI cycle is 4 or 12 ms, the timeout at
  /// least a period, ...): ConfigError whose key is the section's, e.g. "rsi.period".
  void validate() const {
    check("rsi", [&] { rsi.validate(); });
    check("fake_rsi", [&] { fake_rsi.validate(); });
  }

 private:
  template <class F>
  static void check(const std::string& section, F&& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      throw ConfigError(e.file(), section + "." + e.key(), e.value(), e.allowed());
    }
  }
};

}  // namespace tandem::runtime
