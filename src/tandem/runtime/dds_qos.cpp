#include "tandem/runtime/dds_qos.hpp"

#include <stdexcept>

namespace tandem::runtime {

DdsQos::DdsQos(const DdsQosSpec& spec) : q_(dds_create_qos()) {
  if (spec.depth < 1) {
    dds_delete_qos(q_);
    throw std::invalid_argument("DdsQos: depth must be >= 1");
  }
  // A reliable writer whose reader's history is full blocks the (non-RT) publisher at most
  // this long before the write fails.
  dds_qset_reliability(q_,
                       spec.reliability == DdsReliability::reliable ? DDS_RELIABILITY_RELIABLE
                                                                    : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q_, spec.durability == DdsDurability::transient_local
                              ? DDS_DURABILITY_TRANSIENT_LOCAL
                              : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, spec.depth);
  // What a late reader of a transient-local writer gets is Cyclone's durability-service history
  // (keep last 1 by default), not the writer's history: the same depth.
  if (spec.durability == DdsDurability::transient_local)
    dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, spec.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  if (spec.lease > 0.0)
    dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC,
                        static_cast<dds_duration_t>(spec.lease * 1e9));
}

DdsQos::~DdsQos() { dds_delete_qos(q_); }

}  // namespace tandem::runtime
