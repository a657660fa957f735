#pragma once
/// Supervisor: the first stage of the 1 kHz pipeline. It turns the driver's status and the
/// measurement into one mode that every later stage obeys, and it holds the command while the
/// cell is not fit to move:
///   - faults: a non-ok read (the driver's fault), NaN/Inf in q or qd, a time stamp that did not
///     advance, the enabling switch released, the e-stop chain open.
///   - a lost or late packet that still carries fresh data (Status::invalid_input with fault
///     lost_packet or late_packet, as RsiDriver reports one) is used as an ok read: counted in
///     late_or_lost_reads() and logged once per episode ("packet_late_start"), and it faults
///     only after `late_reads_to_fault` such reads in a row. A read that faults (no data) faults
///     at once; a timeout is the driver's own (RsiDriverParams::timeout).
///   - a read with fresh data whose stamp jumped back (invalid_input, stale_stamp: the
///     controller restarted) is a stale_stamp fault episode and re-baselines the stamp. Each kind is logged once
///     when it starts ("fault_start") and once when it clears ("fault_clear"), never per period.
///   - mode: ok (later stages command freely), holding (q_set is the last good command), stopped
///     (e-stop or driver timeout: holding, and the stop output set).
///   - before the first good read the held command is the executor's incoming q_set (its
///     q_expected): later stages never reach the driver raw while reads fail from the start.
///   - resume: only after every fault has cleared AND the operator has re-enabled: a press of
///     the enabling switch (released -> pressed) while no other fault is active. A switch held
///     through the fault does not resume the robot.
///   - autonomous motion (require_enabling(false): a playback, an approach) needs no enabling
///     switch (it is the hand-guiding device's), so its release is no fault; the switch to
///     autonomous is the operator's start command, which clears a pending re-enable if nothing
///     else is wrong in the next period ("supervisor_resume", "autonomous_start"). A fault during
///     autonomous motion still holds the robot until a press of the switch with no fault.
/// Its companion output_stage(), added last to the pipeline, enforces the mode on whatever the
/// later stages wrote: while not ok it writes the held command back; in every mode q_set moves
/// at most velocity_limit x period per joint and period (so resuming never jumps) and a NaN
/// q_set is replaced by the last one sent. Units: rad, rad/s, s.

#include <cstdint>

#include "tandem/core/config.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::runtime {

enum class SupervisorMode : std::uint8_t {
  ok,       ///< later stages command the robot
  holding,  ///< the command is held at the last good q_set
  stopped,  ///< held, and the stop output is set (e-stop, driver timeout)
};

const char* to_string(SupervisorMode m) noexcept;

struct SupervisorParams {
  /// rad/s per joint (> 0): the largest q_set change per period is velocity_limit x period.
  JointVec velocity_limit;
  /// Lost/late reads with fresh data in a row tolerated; the next one faults (>= 1).
  int late_reads_to_fault = 3;

  /// The keys a scenario sets in `cell.runtime.supervisor` (the limits are the robot model's).
  template <class V>
  void visit(V& v) {
    v("late_reads_to_fault", late_reads_to_fault, Range::closed(1, 1000), "reads");
  }
};

class Supervisor final : public Stage {
 public:
  /// Validates the limits (ConfigError naming the key and joint).
  explicit Supervisor(const SupervisorParams& p);

  const char* name() const noexcept override { return "supervisor"; }
  /// First in the pipeline: detects faults, logs their edges, sets the mode, holds the command.
  void update(Cycle& c) noexcept override;

  SupervisorMode mode() const noexcept { return mode_; }
  /// Bit (1 << DriverFault) for each fault active this period.
  std::uint32_t active_faults() const noexcept { return active_; }
  bool fault_active(DriverFault f) const noexcept { return (active_ & bit(f)) != 0; }
  /// Periods spent not ok since construction.
  std::int64_t periods_not_ok() const noexcept { return periods_not_ok_; }
  /// Reads that were lost or late but carried fresh data, since construction.
  std::int64_t late_or_lost_reads() const noexcept { return late_reads_; }

  /// True (the default): the enabling switch must be held (hand guiding). False: autonomous
  /// motion; turning it off is a start command (see the file comment). Real-time safe; call it
  /// from a stage or between periods, on the executor's thread.
  void require_enabling(bool required) noexcept {
    if (enabling_required_ && !required) start_requested_ = true;
    enabling_required_ = required;
  }
  bool enabling_required() const noexcept { return enabling_required_; }

  /// The stage to add last to the same pipeline (see the file comment).
  Stage& output_stage() noexcept { return output_; }

 private:
  class Output final : public Stage {
   public:
    explicit Output(Supervisor& s) : s_(s) {}
    const char* name() const noexcept override { return "supervisor_output"; }
    void update(Cycle& c) noexcept override { s_.enforce(c); }

   private:
    Supervisor& s_;
  };

  static constexpr std::uint32_t bit(DriverFault f) noexcept {
    return std::uint32_t{1} << static_cast<unsigned>(f);
  }
  void log_edges(const Cycle& c, std::uint32_t before, std::uint32_t now) noexcept;
  void enforce(Cycle& c) noexcept;

  SupervisorParams p_;
  Output output_{*this};
  SupervisorMode mode_ = SupervisorMode::holding;
  std::uint32_t driver_faults_ = 0;    // from the read status, renewed every period
  std::uint32_t measured_faults_ = 0;  // from the measurement, kept while reads fail
  std::uint32_t active_ = 0;
  bool have_stamp_ = false;
  std::int64_t last_stamp_ns_ = 0;
  bool initialised_ = false;  // held_ and sent_ hold the robot's pose (a good read came)
  bool seeded_ = false;       // held_ and sent_ hold the incoming command (before a good read)
  int late_in_row_ = 0;       // lost/late reads with fresh data in a row
  std::int64_t late_reads_ = 0;
  bool must_reenable_ = false;
  bool enabling_required_ = true;
  bool start_requested_ = false;
  bool switch_released_ = false;  // the switch's last known state, whatever the policy
  JointVec held_;  // rad: the last good command
  JointVec sent_;  // rad: the q_set that left the pipeline last period
  std::int64_t periods_not_ok_ = 0;
};

}  // namespace tandem::runtime
