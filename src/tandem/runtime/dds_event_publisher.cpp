#include "tandem/runtime/dds_event_publisher.hpp"

#include "tandem/runtime/dds_wire.hpp"

namespace tandem::runtime {

namespace {
DdsQosSpec with_lease(DdsQosSpec q, double lease) {
  q.lease = lease;
  return q;
}
}  // namespace

CellEventPublisher::CellEventPublisher(const DdsParticipant& participant,
                                       const CellEventPublisherParams& p)
    : p_(p),
      event_ring_(p.queue),
      schedule_ring_(p.queue),
      entries_(ScheduleRecord::kMaxEntries) {
  if (p.events)
    event_writer_ = std::make_unique<DdsWriter>(participant, tandem_msgs_msg_dds__TaskEvent__desc,
                                                kEventsTopic, with_lease(DdsQosSpec::event(p.event_depth), p.lease));
  if (p.schedules)
    schedule_writer_ = std::make_unique<DdsWriter>(participant, tandem_msgs_msg_dds__Schedule__desc, kScheduleTopic,
                                                   with_lease(DdsQosSpec::event(p.schedule_depth), p.lease));
  thread_ = std::thread([this] { run(); });
}

CellEventPublisher::~CellEventPublisher() { stop(); }

std::uint64_t CellEventPublisher::dropped() const noexcept {
  return event_ring_.dropped() + schedule_ring_.dropped() + bad_.load(std::memory_order_relaxed);
}

bool CellEventPublisher::push(const TaskEventRecord& e) noexcept {
  const auto in = [](int i, const std::vector<std::string>& v) {
    return i >= -1 && i < static_cast<int>(v.size());
  };
  if (!event_writer_) return false;  // not this process's to publish
  if (!in(e.task, p_.tasks) || !in(e.worker, p_.workers) || e.method < 0 ||
      e.method >= static_cast<int>(p_.methods.size())) {
    bad_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const bool ok = event_ring_.push(e);
  signal_.fetch_add(1, std::memory_order_release);
  signal_.notify_one();  // a futex wake only when the thread sleeps on it
  return ok;
}

bool CellEventPublisher::push(const ScheduleRecord& s) noexcept {
  if (!schedule_writer_) return false;
  if (s.count < 0 || s.count > ScheduleRecord::kMaxEntries || s.method < 0 ||
      s.method >= static_cast<int>(p_.methods.size())) {
    bad_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const bool ok = schedule_ring_.push(s);
  signal_.fetch_add(1, std::memory_order_release);
  signal_.notify_one();
  return ok;
}

void CellEventPublisher::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  signal_.fetch_add(1, std::memory_order_release);
  signal_.notify_one();
  thread_.join();
}

const char* CellEventPublisher::name(const std::vector<std::string>& names, int i) const noexcept {
  return i >= 0 && i < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(i)].c_str()
                                                      : "";
}

void CellEventPublisher::publish(const TaskEventRecord& e) noexcept {
  static const std::string frame;  // events have no frame
  tandem_msgs_msg_dds__TaskEvent_ m{};
  m.header = make_header(e.time, frame);
  // Cyclone only reads the strings while it serialises: pointers into our own names.
  m.task = const_cast<char*>(name(p_.tasks, e.task));
  m.worker = const_cast<char*>(name(p_.workers, e.worker));
  m.kind = static_cast<std::uint8_t>(e.kind);
  m.method = const_cast<char*>(name(p_.methods, e.method));
  m.cycle = static_cast<std::uint32_t>(e.cycle);
  if (!event_writer_->write(&m)) errors_.fetch_add(1, std::memory_order_relaxed);
  events_.fetch_add(1, std::memory_order_relaxed);
}

void CellEventPublisher::publish(const ScheduleRecord& s) noexcept {
  static const std::string frame;
  tandem_msgs_msg_dds__ScheduleEntry_* entries = entries_.data();
  for (int k = 0; k < s.count; ++k) {
    const ScheduleRecord::Entry& in = s.entries[static_cast<std::size_t>(k)];
    entries[k].task = const_cast<char*>(name(p_.tasks, in.task));
    entries[k].worker = const_cast<char*>(name(p_.workers, in.worker));
    entries[k].start = in.start;
    entries[k].end = in.end;
  }
  tandem_msgs_msg_dds__Schedule_ m{};
  m.header = make_header(s.time, frame);
  m.revision = s.revision;
  m.entries._maximum = m.entries._length = static_cast<std::uint32_t>(s.count);
  m.entries._buffer = entries;
  m.entries._release = false;
  m.method = const_cast<char*>(name(p_.methods, s.method));
  m.cycle = static_cast<std::uint32_t>(s.cycle);
  if (!schedule_writer_->write(&m)) errors_.fetch_add(1, std::memory_order_relaxed);
  schedules_.fetch_add(1, std::memory_order_relaxed);
}

void CellEventPublisher::run() {
  TaskEventRecord e;
  ScheduleRecord s;
  for (;;) {
    const std::uint32_t seen = signal_.load(std::memory_order_acquire);
    // Schedules first: an event pushed after a schedule came into force is read after it.
    while (schedule_ring_.pop(s)) publish(s);
    while (event_ring_.pop(e)) publish(e);
    if (stop_.load(std::memory_order_acquire)) {
      while (schedule_ring_.pop(s)) publish(s);
      while (event_ring_.pop(e)) publish(e);
      return;
    }
    signal_.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace tandem::runtime
