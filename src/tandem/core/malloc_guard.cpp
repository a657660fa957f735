#include "tandem/core/malloc_guard.hpp"

#include <cstddef>

namespace {
// Per thread, so allocations of other threads (e.g. a logger) are not counted.
thread_local long t_count = 0;
thread_local bool t_active = false;
inline void note() noexcept {
  if (t_active) ++t_count;
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer the allocator is ASan's own: replacing malloc would bypass its checks
// (and fight its interceptors). ASan instead calls a hook on every allocation it serves (malloc,
// calloc, realloc, the aligned variants, operator new), which counts the same events.
// GCC 12 ships no <sanitizer/allocator_interface.h>; the function is in libasan.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t),
    void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, std::size_t) { note(); }
void on_free(const volatile void*) {}
bool install_hooks() noexcept {
  return __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
}
}  // namespace

namespace tandem {
bool MallocGuard::counting() noexcept {
  static const bool installed = install_hooks();
  return installed;
}
}  // namespace tandem

#else
// glibc's own allocator entry points, to which the replacements below forward.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

namespace tandem {
bool MallocGuard::counting() noexcept { return true; }
}  // namespace tandem
#endif

namespace tandem {

MallocGuard::MallocGuard() noexcept : start_(t_count), was_active_(t_active) {
  counting();  // under ASan, installs the hook on first use
  t_active = true;
}
MallocGuard::~MallocGuard() { t_active = was_active_; }
long MallocGuard::count() const noexcept { return t_count - start_; }

}  // namespace tandem
