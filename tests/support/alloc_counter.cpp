// Per-thread allocation counting at the C allocator (see alloc_counter.hpp).
#include "alloc_counter.hpp"

#include <Eigen/Core>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#if defined(__SANITIZE_ADDRESS__)
#define MOTIONGEN_ALLOC_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MOTIONGEN_ALLOC_HOOKS 1
#endif
#endif

namespace {
// Initial-exec TLS in the executable: reading it never allocates, so malloc may touch it.
thread_local std::size_t g_allocations = 0;
}  // namespace

#if defined(MOTIONGEN_ALLOC_HOOKS)
// ASan replaces malloc and operator new; its hook sees every allocation it serves.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                          void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { ++g_allocations; }
void on_free(const volatile void*) {}
const bool g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
}  // namespace
bool motiongen::test::counts_c_allocations() { return g_hooks_installed; }

#elif defined(__GLIBC__)
// glibc's own entry points, exported for exactly this use (interposing malloc in a program).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
void* memalign(std::size_t align, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(align, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  ++g_allocations;
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  ++g_allocations;
  void* p = __libc_memalign(align, size);
  if (p == nullptr && size != 0) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}  // extern "C"
bool motiongen::test::counts_c_allocations() { return true; }

#else
bool motiongen::test::counts_c_allocations() { return false; }
#endif

namespace motiongen::test {

std::size_t allocation_count() { return g_allocations; }

AllocationCounter::AllocationCounter(Mode mode)
    : start_(allocation_count()), restore_eigen_(mode == kForbidEigenMalloc), eigen_was_allowed_(true) {
#if defined(EIGEN_RUNTIME_NO_MALLOC)
  if (restore_eigen_) {
    eigen_was_allowed_ = Eigen::internal::is_malloc_allowed();
    Eigen::internal::set_is_malloc_allowed(false);
  }
#endif
}

AllocationCounter::~AllocationCounter() {
#if defined(EIGEN_RUNTIME_NO_MALLOC)
  if (restore_eigen_) Eigen::internal::set_is_malloc_allowed(eigen_was_allowed_);
#endif
}

}  // namespace motiongen::test
