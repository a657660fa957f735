#pragma once
/// A topic with its writer or its reader, for one idlc type (C API). The writer's write() is
/// what the publisher thread calls (it serialises and sends; never on the RT thread). The
/// reader's take() waits on a waitset for data or for wake(), so its thread can be stopped
/// without polling. Not real-time.

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "tandem/runtime/dds_participant.hpp"
#include "tandem/runtime/dds_qos.hpp"

namespace tandem::runtime {

class DdsWriter {
 public:
  /// Creates (or finds) the topic `name` of `type` and a writer on it. std::runtime_error if
  /// Cyclone refuses (e.g. the name is taken by another type in this participant).
  DdsWriter(const DdsParticipant& participant, const dds_topic_descriptor_t& type,
            const std::string& name, const DdsQosSpec& qos);
  /// Serialises and sends `sample` (a pointer to the idlc struct of `type`). Returns false on
  /// a Cyclone error (counted in errors()); a best-effort write never waits for readers.
  bool write(const void* sample) noexcept;
  /// Readers currently matched (discovery done).
  std::uint32_t matched() const noexcept;
  std::uint64_t written() const noexcept { return written_; }
  std::uint64_t errors() const noexcept { return errors_; }
  dds_entity_t handle() const noexcept { return writer_.get(); }

 private:
  DdsEntity topic_, writer_;
  std::uint64_t written_ = 0, errors_ = 0;
};

class DdsReader {
 public:
  DdsReader(const DdsParticipant& participant, const dds_topic_descriptor_t& type,
            const std::string& name, const DdsQosSpec& qos);
  /// Waits up to `timeout` s for samples (or wake()), then takes up to kBatch and calls
  /// f(const void* sample) for each one with valid data (disposals and unregistrations carry
  /// none). Returns the samples passed to f. Only one thread may call it.
  template <class F>
  int take(F&& f, double timeout) {
    if (!wait(timeout)) return 0;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader_.get(), samples, infos, kBatch, kBatch);
    if (n <= 0) return 0;
    int used = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      f(static_cast<const void*>(samples[i]));
      ++used;
    }
    dds_return_loan(reader_.get(), samples, n);
    return used;
  }
  /// Makes a waiting take() return (from any thread).
  void wake() noexcept { dds_set_guardcondition(guard_.get(), true); }
  /// Writers currently matched.
  std::uint32_t matched() const noexcept;
  /// Matched writers whose liveliness is asserted now: one whose process died drops out once
  /// its lease (DdsQosSpec::lease, offered by the writer) has expired.
  std::uint32_t writers_alive() const noexcept;
  /// Writers currently not alive (lease expired, process gone).
  std::uint32_t liveliness_lost() const noexcept;
  dds_entity_t handle() const noexcept { return reader_.get(); }

  static constexpr std::uint32_t kBatch = 16;

 private:
  bool wait(double timeout) noexcept;  // true when data may be there
  DdsEntity topic_, reader_, readcond_, guard_, waitset_;
};

}  // namespace tandem::runtime
