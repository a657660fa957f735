#pragma once
/// A subscription that lands in a stage's mailbox: a reader thread takes samples of one topic,
/// checks and decodes them (dds_wire.hpp) and writes the good ones into a Latest<Plain>, which
/// the real-time loop reads wait-free. Malformed samples (sizes that disagree, NaN, a bad stamp)
/// never reach the mailbox: they are dropped and counted, with the last reason kept.
/// Construction and destruction are not real-time; read() is.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/dds_wire.hpp"
#include "tandem/runtime/latest.hpp"

namespace tandem::runtime {

template <class Wire, class Plain>
class DdsMailbox {
 public:
  DdsMailbox(const DdsParticipant& participant, const dds_topic_descriptor_t& type,
             const std::string& topic, const DdsQosSpec& qos = DdsQosSpec::state())
      : reader_(participant, type, topic, qos), thread_([this] { run(); }) {}
  ~DdsMailbox() {
    stop_.store(true, std::memory_order_release);
    reader_.wake();
    thread_.join();
  }
  DdsMailbox(const DdsMailbox&) = delete;
  DdsMailbox& operator=(const DdsMailbox&) = delete;

  /// Real-time side: the newest good sample; true when it is new since the last read.
  bool read(Plain& out) noexcept { return latest_.read(out); }

  std::uint64_t received() const noexcept { return received_.load(std::memory_order_acquire); }
  std::uint64_t accepted() const noexcept { return accepted_.load(std::memory_order_acquire); }
  std::uint64_t malformed() const noexcept { return malformed_.load(std::memory_order_acquire); }
  WireCheck last_problem() const noexcept { return last_problem_.load(std::memory_order_acquire); }
  /// Writers alive now (liveliness): 0 once the publishing process is gone and its lease out.
  std::uint32_t writers_alive() const noexcept { return reader_.writers_alive(); }
  const DdsReader& reader() const noexcept { return reader_; }

 private:
  void run() {
    Plain p;
    while (!stop_.load(std::memory_order_acquire)) {
      reader_.take(
          [&](const void* s) {
            const WireCheck c = decode(*static_cast<const Wire*>(s), p);
            if (c == WireCheck::ok) {
              latest_.write(p);
              accepted_.fetch_add(1, std::memory_order_release);
            } else {
              last_problem_.store(c, std::memory_order_release);
              malformed_.fetch_add(1, std::memory_order_release);
            }
            received_.fetch_add(1, std::memory_order_release);
          },
          0.5);
    }
  }

  DdsReader reader_;
  Latest<Plain> latest_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> received_{0}, accepted_{0}, malformed_{0};
  std::atomic<WireCheck> last_problem_{WireCheck::ok};
  std::thread thread_;  // last: starts after everything it uses
};

using JointStateMailbox = DdsMailbox<sensor_msgs_msg_dds__JointState_, JointStateSample>;
using WrenchMailbox = DdsMailbox<geometry_msgs_msg_dds__WrenchStamped_, WrenchSample>;
using PoseMailbox = DdsMailbox<geometry_msgs_msg_dds__PoseStamped_, PoseSample>;
using SkeletonMailbox = DdsMailbox<tandem_msgs_msg_dds__SkeletonFused_, SkeletonSample>;

}  // namespace tandem::runtime
