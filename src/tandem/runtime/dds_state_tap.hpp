#pragma once
/// The recorder-tap position of the 1 kHz pipeline for DDS: at `rate` Hz it copies
/// the period's measurement (q, qd, F/T) with the cell time, and the TCP pose from the
/// kinematics when given one, into a CellState and pushes it to the CellStatePublisher. That
/// is all the loop does for the network: no DDS call, no allocation (the publisher's thread
/// encodes and writes). Put it last in the pipeline. Real-time safe.

#include <cstdint>

#include "tandem/model/kinematics.hpp"
#include "tandem/runtime/dds_cell_publisher.hpp"
#include "tandem/runtime/stage.hpp"

namespace tandem::runtime {

class DdsStateTap final : public Stage {
 public:
  /// rate: Hz, rounded to a whole number of loop periods (100 Hz at 1 kHz: every 10th
  /// period, from period 0); 0 or above the loop's rate: every period. kin (optional, not
  /// owned): the TCP pose of the measured q. ConfigError for a negative or NaN rate.
  DdsStateTap(CellStatePublisher& publisher, double rate, const model::Kinematics* kin = nullptr);
  const char* name() const noexcept override { return "dds_state_tap"; }
  void update(Cycle& c) noexcept override;
  std::uint64_t pushes() const noexcept { return pushes_; }

 private:
  CellStatePublisher& publisher_;
  double rate_;
  std::int64_t divisor_ = 0;  // resolved from the loop's period on the first update
  const model::Kinematics* kin_;
  CellState state_;
  std::uint64_t pushes_ = 0;
};

}  // namespace tandem::runtime
