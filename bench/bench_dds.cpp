// BM_DdsPublishJointState: one sensor_msgs/JointState of 6 joints encoded (JointStateEncoder)
// and written with Cyclone's dds_write (serialisation into XCDR1 and the write path), best
// effort, on the loopback configuration (domain 150). Arg 0: no reader matched (encode +
// serialise + write); arg 1: a reader of another participant in this process matched (plus
// Cyclone's delivery into its history). What the publisher thread spends per state; the RT
// loop spends BM_DdsStatePush. Target (issue 20): <= 10 us.
// BM_DdsStatePush: what the 1 kHz loop pays to publish: one CellState copied into the
// publisher's queue and the wake-up of its thread (a state dropped when the queue is full
// costs the same or less).
#include <chrono>
#include <memory>
#include <thread>

#include <benchmark/benchmark.h>

#include "tandem/runtime/dds_cell_publisher.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/dds_wire.hpp"

namespace {

using namespace tandem;

runtime::DdsParams bench_domain() {
  runtime::DdsParams p;
  p.domain_id = 150;
  p.config = runtime::loopback_config();
  return p;
}

void BM_DdsPublishJointState(benchmark::State& st) {
  const runtime::DdsParticipant participant(bench_domain());
  const runtime::DdsParticipant other(bench_domain());
  runtime::DdsWriter writer(participant, sensor_msgs_msg_dds__JointState__desc,
                            "rt/bench_joint_states", runtime::DdsQosSpec::state());
  std::unique_ptr<runtime::DdsReader> reader;
  if (st.range(0) == 1) {
    reader =
        std::make_unique<runtime::DdsReader>(other, sensor_msgs_msg_dds__JointState__desc,
                                             "rt/bench_joint_states", runtime::DdsQosSpec::state());
    for (int i = 0; i < 500 && writer.matched() == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (writer.matched() == 0) st.SkipWithError("the reader did not match");
  }
  runtime::JointStateEncoder enc(
      {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"});
  runtime::JointStateSample s;
  s.position = (JointVec(6) << 0.1, -1.2, 1.3, -0.4, 0.5, -0.6).finished();
  s.velocity = JointVec::Constant(6, 0.01);
  double t = 0.0;
  for (auto _ : st) {
    s.stamp = (t += 0.001);
    writer.write(&enc.encode(s));
  }
  if (writer.errors() > 0) st.SkipWithError("dds_write failed");
  st.counters["readers"] = writer.matched();
}
BENCHMARK(BM_DdsPublishJointState)->Arg(0)->Arg(1);

void BM_DdsStatePush(benchmark::State& st) {
  const runtime::DdsParticipant participant(bench_domain());
  runtime::CellStatePublisherParams p;
  p.joint_names = {"a", "b", "c", "d", "e", "f"};
  p.clock = false;
  runtime::CellStatePublisher pub(participant, p);
  runtime::CellState s;
  s.q = JointVec::Constant(6, 0.1);
  s.qd = JointVec::Constant(6, 0.0);
  s.ft_valid = true;
  for (auto _ : st) {
    s.time += 0.001;
    pub.push(s);
  }
  pub.stop();
  st.counters["dropped_fraction"] =
      static_cast<double>(pub.dropped()) / static_cast<double>(pub.pushed());
}
BENCHMARK(BM_DdsStatePush);

}  // namespace
