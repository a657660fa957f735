#include "tandem/runtime/sim_executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tandem/runtime/monotonic_clock.hpp"

namespace tandem::runtime {

SimExecutor::SimExecutor(sim::Cell& cell, SimDriver& driver, Pipeline& pipeline, EventLog& events,
                         WorkerLane* lane)
    : cell_(cell), driver_(driver), pipeline_(pipeline), events_(events), lane_(lane), period_(driver.period()) {
  driver_.set_hook(this);
}

SimExecutor::~SimExecutor() { driver_.set_hook(nullptr); }

std::size_t SimExecutor::add_rate_group(Pipeline& pipeline, const RateGroupParams& p) {
  groups_.push_back(Group{&pipeline, rate_schedule(period_, p)});
  return groups_.size() - 1;
}

void SimExecutor::start(const JointVec& q0) {
  driver_.start(q0);
  command_.q_set = q0;
  command_.stop = false;
  measurement_.q = q0;
  measurement_.qd = JointVec::Zero(q0.size());
}

void SimExecutor::on_period() noexcept {
  if (lane_) lane_->begin_period(index_);
  Cycle c;
  c.index = index_;
  c.time = cell_.time();
  c.period = period_;
  c.read_status = driver_.read(measurement_);
  c.fault = c.read_status == Status::ok ? DriverFault::none : driver_.fault();
  if (c.read_status != Status::ok) ++read_faults_;
  // Each fault once when it starts and once when it clears.
  if (c.fault != last_fault_) {
    if (c.fault != DriverFault::none)
      events_.add(c.time, "driver_fault", to_string(c.fault));
    else
      events_.add(c.time, "driver_fault_cleared", to_string(last_fault_));
    last_fault_ = c.fault;
  }
  c.measurement = &measurement_;
  c.command = &command_;
  c.events = &events_;
  pipeline_.run(c);
  const DriverFault wf = driver_.write(command_) == Status::ok ? DriverFault::none : driver_.fault();
  if (wf != DriverFault::none) ++write_faults_;
  if (wf != last_write_fault_) {
    events_.add(c.time, wf != DriverFault::none ? "write_fault" : "write_fault_cleared",
                to_string(wf != DriverFault::none ? wf : last_write_fault_));
    last_write_fault_ = wf;
  }
  run_rate_groups(c.time);
  if (lane_) lane_->run_posted(index_);  // the worker's share, in lock-step (not the stages')
  ++index_;
}

void SimExecutor::run_rate_groups(double time) noexcept {
  for (Group& g : groups_) {
    if (!g.schedule.due(index_)) continue;
    // The group's own count and period; no measurement or command: those are the base loop's,
    // and under RealtimeExecutor another thread's (values cross through Latest<T>).
    Cycle c;
    c.index = g.runs++;
    c.time = time;
    c.period = g.schedule.period;
    c.events = &events_;
    g.pipeline->run(c);
  }
}

SimRunStats SimExecutor::run(const SimRunLimits& l) {
  SimRunStats s;
  const auto t0 = std::chrono::steady_clock::now();
  const long every = std::max(1L, l.progress_every);
  const std::int64_t start_ns = monotonic_now_ns();
  for (long k = 0; k < l.max_steps; ++k) {
    if (l.done && l.done()) break;
    cell_.step();
    ++s.steps;
    if (l.pace > 0.0) {
      const std::int64_t due = start_ns + std::llround(cell_.time() / l.pace * 1e9);
      if (monotonic_now_ns() > due) {
        ++s.overruns;
      } else {
        sleep_until_ns(due);
        if (l.lateness) l.lateness->add(monotonic_now_ns() - due);
      }
    }
    if (l.progress && cell_.steps() % every == 0)
      l.progress(l.expected_time > 0 ? std::min(1.0, cell_.time() / l.expected_time)
                                     : static_cast<double>(k) / static_cast<double>(l.max_steps));
  }
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.sim_time = cell_.time();
  return s;
}

}  // namespace tandem::runtime
