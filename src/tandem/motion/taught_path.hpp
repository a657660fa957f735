#pragma once
/// A path taught by walk-through programming (thesis ch. 2, sec. 2.3): while the operator drags
/// the robot, the controller records time-stamped TCP poses, joint positions and the tool I/O
/// flag (spray gun on/off, the buttons on the handle); the robot later plays the path back
/// (see joint_playback.hpp). File format and choices: docs/teach-and-playback.md.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "tandem/core/status.hpp"
#include "tandem/core/types.hpp"

namespace tandem::motion {

/// One recorded sample.
struct PathSample {
  double t = 0.0;        ///< s, recording time (strictly increasing along a path)
  Pose pose;             ///< pose of the TCP in the robot base frame (m, unit quaternion)
  JointVec q;            ///< rad (or m), measured joint positions, size dof
  bool tool_on = false;  ///< tool I/O flag (spray on) from this sample until the next one
};

/// An append-only list of samples with strictly increasing time stamps.
class TaughtPath {
 public:
  /// A path whose joint count is fixed by the first appended sample.
  TaughtPath() = default;
  /// A path of `dof` joints (1..kMaxJoints); throws std::invalid_argument otherwise.
  explicit TaughtPath(int dof);

  /// Reserves room for n samples, so that the next appends do not allocate.
  void reserve(std::size_t n);
  /// Appends a sample. Returns Status::invalid_input and keeps nothing if t does not increase
  /// strictly, anything is non-finite, the quaternion is not unit (|‖q‖ − 1| > 1e-6), or q has
  /// the wrong size (or, on a default-constructed empty path, a size outside 1..kMaxJoints).
  /// Real-time safe while size() < capacity (reserve() first): no allocation, no exception.
  /// Beyond the capacity it allocates (the vector grows); if that allocation fails it returns
  /// Status::fault and keeps nothing.
  Status append(const PathSample& s) noexcept;

  const std::vector<PathSample>& samples() const noexcept { return samples_; }
  std::size_t size() const noexcept { return samples_.size(); }
  std::size_t capacity() const noexcept { return samples_.capacity(); }
  bool empty() const noexcept { return samples_.empty(); }
  /// s, last minus first time stamp (0 for fewer than two samples).
  double duration() const noexcept;
  /// Joints per sample (0 until fixed, for a default-constructed path).
  int dof() const noexcept { return dof_; }
  /// Drops the samples; keeps the capacity and the joint count.
  void clear() noexcept {
    samples_.clear();
    lines_.clear();
  }
  /// The file a loaded path came from ("" for a recorded one), for messages.
  const std::string& source() const noexcept { return source_; }
  /// 0-based line of sample i in source() (-1 for a recorded path), for messages.
  int source_line(std::size_t i) const noexcept {
    return i < lines_.size() ? lines_[i] : -1;
  }

  /// Writes CSV: a header line `t,x,y,z,qw,qx,qy,qz,q1,...,qn,tool_on` and one row per sample,
  /// every number with %.17g so that load(save(p)) == p bit for bit; tool_on is 0 or 1.
  /// Throws std::runtime_error naming the file if it cannot be written.
  void save(const std::filesystem::path& file) const;
  /// Reads a file written by save(). The joint count is taken from the header. Throws
  /// ConfigError naming the file, the line, the column and the offending value (bad header,
  /// wrong field count, a field that is not a number, tool_on not 0/1, time not increasing,
  /// non-finite values, non-unit quaternion).
  static TaughtPath load(const std::filesystem::path& file);

 private:
  int dof_ = 0;
  std::vector<PathSample> samples_;
  std::string source_;      // set by load()
  std::vector<int> lines_;  // set by load(): the file line of each sample
};

}  // namespace tandem::motion
