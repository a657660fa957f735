#include "tandem/runtime/dds_state_tap.hpp"

#include <algorithm>
#include <cmath>

#include "tandem/core/config.hpp"

namespace tandem::runtime {

DdsStateTap::DdsStateTap(CellStatePublisher& publisher, double rate, const model::Kinematics* kin)
    : publisher_(publisher), rate_(rate), kin_(kin) {
  if (!(rate >= 0.0) || !std::isfinite(rate))
    throw ConfigError("", "dds rate", std::to_string(rate), ">= 0 Hz (0: every period)");
}

void DdsStateTap::update(Cycle& c) noexcept {
  if (c.measurement == nullptr) return;
  if (divisor_ == 0)
    divisor_ = rate_ > 0.0 ? std::max<std::int64_t>(1, std::llround(1.0 / (rate_ * c.period))) : 1;
  if (c.index % divisor_ != 0) return;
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
