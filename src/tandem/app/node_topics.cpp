#include "tandem/app/node_topics.hpp"

#include <cmath>

#include <fmt/format.h>

#include "tandem/core/config.hpp"

namespace tandem::app {

void check(const NodeOptions& o) {
  const auto positive = [](const char* flag, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw ConfigError("tandem node", flag, fmt::format("{}", v), "a finite number > 0");
  };
  positive("--lease", o.lease);
  positive("--wait", o.wait);
  positive("--answer-timeout", o.answer_timeout);
  positive("--state-rate", o.state_rate);
  positive("--pace", o.pace);
}

runtime::DdsParams node_dds_params(const NodeOptions& o) {
  runtime::DdsParams p;
  p.domain_id = o.domain ? *o.domain : runtime::domain_id_from_env();
  p.config = o.config;
  return p;
}

runtime::DdsQosSpec node_qos(const NodeOptions& o) {
  // Lock-step: one period in flight at a time, so a short history never overflows.
  runtime::DdsQosSpec q = o.lockstep ? runtime::DdsQosSpec{runtime::DdsReliability::reliable,
                                                           runtime::DdsDurability::volatile_, 16,
                                                           0.0}
                                     : runtime::DdsQosSpec::state();
  q.lease = o.lease;
  return q;
}

}  // namespace tandem::app
