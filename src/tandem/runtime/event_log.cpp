#include "tandem/runtime/event_log.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace tandem::runtime {

EventLog::EventLog(std::size_t capacity) : events_(capacity) {}

void EventLog::add(double time, const char* kind, const char* detail, double value) noexcept {
  ++total_;
  if (size_ < events_.size()) events_[size_++] = {time, kind, detail, value};
}

std::size_t EventLog::count(const char* kind) const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < size_; ++i) n += std::strcmp(events_[i].kind, kind) == 0;
  return n;
}

std::string EventLog::first(const char* kind, std::size_t most) const {
  std::string text;
  for (std::size_t i = 0, n = 0; i < size_ && n < most; ++i)
    if (std::strcmp(events_[i].kind, kind) == 0)
      text += fmt::format("{}{} at {:.3f} s", n++ ? ", " : "", events_[i].detail, events_[i].time);
  return text;
}

void EventLog::write_csv(const std::filesystem::path& path) const {
  std::ofstream out(path);
  out << "time,kind,detail,value\n";
  for (std::size_t i = 0; i < size_; ++i)
    out << fmt::format("{:.6f},{},{},{}\n", events_[i].time, events_[i].kind, events_[i].detail, events_[i].value);
  if (dropped() > 0) out << fmt::format(",dropped,,{}\n", dropped());
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace tandem::runtime
