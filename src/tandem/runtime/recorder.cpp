#include "tandem/runtime/recorder.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace tandem::runtime {

namespace {

void write_rows(std::ostream& out, const Recorder& r, std::size_t from, std::size_t to) {
  std::string line;
  for (std::size_t k = from; k < to; ++k) {
    line.clear();
    for (std::size_t i = 0; i < r.width(); ++i) {
      if (i) line += ',';
      const double v = r.at(k, i);
      line += std::isfinite(v) ? fmt::format("{:.9g}", v) : "nan";
    }
    out << line << '\n';
  }
}

}  // namespace

Recorder::Recorder(std::vector<std::string> channels, std::size_t capacity)
    : channels_(std::move(channels)),
      width_(channels_.size()),
      capacity_(capacity),
      data_(capacity * width_, std::numeric_limits<double>::quiet_NaN()) {}

bool Recorder::new_row() noexcept {
  commit();  // the previous row is complete
  // Full: every slot holds a row the writer has not drained yet.
  if (rows_ - drained_.load(std::memory_order_acquire) >= capacity_) {
    dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    writing_ = false;
    return false;
  }
  double* row = &data_[slot(rows_)];
  for (std::size_t i = 0; i < width_; ++i) row[i] = std::numeric_limits<double>::quiet_NaN();
  ++rows_;
  writing_ = true;
  return true;
}

bool Recorder::add_row(const double* values, std::size_t n) noexcept {
  if (!new_row()) return false;
  for (std::size_t i = 0; i < n && i < width_; ++i) set(i, values[i]);
  return true;
}

std::size_t Recorder::channel(const std::string& name) const {
  for (std::size_t i = 0; i < width_; ++i)
    if (channels_[i] == name) return i;
  throw std::out_of_range("Recorder: no channel " + name);
}

void Recorder::check_held(const char* what) const {
  if (rows_ > capacity_)
    throw std::logic_error(std::string("Recorder::") + what + ": " +
                           std::to_string(rows_ - capacity_) +
                           " rows were overwritten after draining; the drained CSV holds them");
}

std::vector<double> Recorder::values(const std::string& name) const {
  check_held("values");
  const std::size_t c = channel(name);
  std::vector<double> out;
  out.reserve(rows_);
  for (std::size_t k = 0; k < rows_; ++k) out.push_back(at(k, c));
  return out;
}

void Recorder::write_header(std::ostream& out) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) out << (i ? "," : "") << channels_[i];
  out << '\n';
}

void Recorder::write_csv(const std::filesystem::path& path) const {
  check_held("write_csv");
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  write_header(out);
  write_rows(out, *this, 0, rows_);
  if (!out) throw std::runtime_error("error while writing " + path.string());
}

std::size_t Recorder::drain(const std::filesystem::path& path) {
  const bool first = drained() == 0;
  std::ofstream out(path, first ? std::ios::trunc : std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  if (first) write_header(out);
  const std::size_t n = drain(out);
  out.flush();
  if (!out) throw std::runtime_error("error while writing " + path.string());
  return n;
}

std::size_t Recorder::drain(std::ostream& out) {
  const std::size_t from = drained(), to = committed();
  write_rows(out, *this, from, to);
  // Only rows the stream took are freed (a failed write keeps them; the loop drops instead).
  if (!out) return 0;
  drained_.store(to, std::memory_order_release);
  return to - from;
}

}  // namespace tandem::runtime
