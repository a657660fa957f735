#include "tandem/runtime/dds_endpoint.hpp"

#include <cmath>

namespace tandem::runtime {

namespace {
DdsEntity make_topic(const DdsParticipant& p, const dds_topic_descriptor_t& type,
                     const std::string& name) {
  return DdsEntity(dds_check(dds_create_topic(p.handle(), &type, name.c_str(), nullptr, nullptr),
                             ("topic " + name).c_str()));
}
}  // namespace

DdsWriter::DdsWriter(const DdsParticipant& participant, const dds_topic_descriptor_t& type,
                     const std::string& name, const DdsQosSpec& qos_spec)
    : topic_(make_topic(participant, type, name)) {
  const DdsQos qos(qos_spec);
  writer_ =
      DdsEntity(dds_check(dds_create_writer(participant.handle(), topic_.get(), qos.get(), nullptr),
                          ("writer of " + name).c_str()));
}

bool DdsWriter::write(const void* sample) noexcept {
  if (dds_write(writer_.get(), sample) < 0) {
    ++errors_;
    return false;
  }
  ++written_;
  return true;
}

std::uint32_t DdsWriter::matched() const noexcept {
  dds_publication_matched_status_t s{};
  if (dds_get_publication_matched_status(writer_.get(), &s) < 0) return 0;
  return s.current_count;
}

DdsReader::DdsReader(const DdsParticipant& participant, const dds_topic_descriptor_t& type,
                     const std::string& name, const DdsQosSpec& qos_spec)
    : topic_(make_topic(participant, type, name)) {
  const DdsQos qos(qos_spec);
  reader_ =
      DdsEntity(dds_check(dds_create_reader(participant.handle(), topic_.get(), qos.get(), nullptr),
                          ("reader of " + name).c_str()));
  readcond_ = DdsEntity(
      dds_check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), "read condition"));
  guard_ = DdsEntity(dds_check(dds_create_guardcondition(participant.handle()), "guard condition"));
  waitset_ = DdsEntity(dds_check(dds_create_waitset(participant.handle()), "waitset"));
  dds_check(dds_waitset_attach(waitset_.get(), readcond_.get(), 0), "waitset attach");
  dds_check(dds_waitset_attach(waitset_.get(), guard_.get(), 1), "waitset attach");
}

bool DdsReader::wait(double timeout) noexcept {
  const dds_duration_t t = timeout > 0.0 && std::isfinite(timeout)
                               ? static_cast<dds_duration_t>(timeout * 1e9)
                               : (timeout > 0.0 ? DDS_INFINITY : 0);
  const dds_return_t n = dds_waitset_wait(waitset_.get(), nullptr, 0, t);
  bool woken = false;
  dds_take_guardcondition(guard_.get(), &woken);
  return n > 0;
}

std::uint32_t DdsReader::matched() const noexcept {
  dds_subscription_matched_status_t s{};
  if (dds_get_subscription_matched_status(reader_.get(), &s) < 0) return 0;
  return s.current_count;
}

std::uint32_t DdsReader::writers_alive() const noexcept {
  dds_liveliness_changed_status_t s{};
  if (dds_get_liveliness_changed_status(reader_.get(), &s) < 0) return 0;
  return s.alive_count;
}

std::uint32_t DdsReader::liveliness_lost() const noexcept {
  dds_liveliness_changed_status_t s{};
  if (dds_get_liveliness_changed_status(reader_.get(), &s) < 0) return 0;
  return static_cast<std::uint32_t>(s.not_alive_count);
}

}  // namespace tandem::runtime
