#pragma once
/// Counts heap allocations made by the current thread inside a scope (tests only).
///
///   MallocGuard guard;
///   controller.update(in, out);
///   EXPECT_EQ(guard.count(), 0);
///
/// Linking tandem_test_support replaces malloc/calloc/realloc/aligned allocators (and so
/// operator new, Eigen and KDL, which all end in malloc) with counting forwarders to glibc.
/// Under AddressSanitizer (`make test-sanitize`) malloc stays ASan's and the guard counts through
/// ASan's allocation hook instead, so the no-allocation tests keep running there.

namespace tandem {

class MallocGuard {
 public:
  MallocGuard() noexcept;
  ~MallocGuard();
  MallocGuard(const MallocGuard&) = delete;
  MallocGuard& operator=(const MallocGuard&) = delete;
  /// Allocations (malloc, calloc, realloc, aligned variants) since construction.
  long count() const noexcept;
  /// False if allocations cannot be counted in this build (ASan refused the hook); a test
  /// that relies on count() should then GTEST_SKIP with that reason.
  static bool counting() noexcept;

 private:
  long start_;
  bool was_active_;
};

}  // namespace tandem
