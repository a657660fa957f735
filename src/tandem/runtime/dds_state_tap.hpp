#pragma once
/// The recorder-tap position of the 1 kHz pipeline for DDS: every `divisor`-th period it copies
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
  /// divisor >= 1: publish in periods whose index is a multiple of it (1 kHz / 10 = 100 Hz).
  /// kin (optional, not owned): the TCP pose of the measured q.
  DdsStateTap(CellStatePublisher& publisher, int divisor, const model::Kinematics* kin = nullptr);
  const char* name() const noexcept override { return "dds_state_tap"; }
  void update(Cycle& c) noexcept override;
  std::uint64_t pushes() const noexcept { return pushes_; }

 private:
  CellStatePublisher& publisher_;
  int divisor_;
  const model::Kinematics* kin_;
  CellState state_;
  std::uint64_t pushes_ = 0;
};

}  // namespace tandem::runtime
