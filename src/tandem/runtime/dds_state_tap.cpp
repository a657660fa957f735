#include "tandem/runtime/dds_state_tap.hpp"

#include "tandem/core/config.hpp"

namespace tandem::runtime {

DdsStateTap::DdsStateTap(CellStatePublisher& publisher, int divisor, const model::Kinematics* kin)
    : publisher_(publisher), divisor_(divisor), kin_(kin) {
  if (divisor < 1) throw ConfigError("", "dds divisor", std::to_string(divisor), ">= 1");
}

void DdsStateTap::update(Cycle& c) noexcept {
  if (c.measurement == nullptr || c.index % divisor_ != 0) return;
  const DriverMeasurement& m = *c.measurement;
  state_.time = c.time;
  state_.q = m.q;
  state_.qd = m.qd;
  state_.ft = m.ft;
  state_.ft_valid = m.ft_valid;
  state_.has_tcp = kin_ != nullptr && m.q.size() == kin_->dof();
  if (state_.has_tcp) state_.tcp = kin_->fk(m.q);
  publisher_.push(state_);
  ++pushes_;
}

}  // namespace tandem::runtime
