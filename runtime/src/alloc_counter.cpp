#include "teleop/runtime/alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace teleop::runtime::alloc {

namespace {
thread_local bool t_armed = false;
thread_local std::uint64_t t_count = 0, t_malloc_count = 0;

inline void note() {
  if (t_armed) ++t_count;
}

void* allocate(std::size_t n) {
  note();
  if (n == 0) n = 1;
  for (;;) {
    if (void* p = std::malloc(n)) return p;
    std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
  }
}

void* allocate_aligned(std::size_t n, std::size_t align) {
  note();
  if (n == 0) n = 1;
  n = (n + align - 1) / align * align;  // aligned_alloc wants a multiple of the alignment
  for (;;) {
    if (void* p = std::aligned_alloc(align, n)) return p;
    std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
  }
}
}  // namespace

void arm() { t_armed = true; }
void disarm() { t_armed = false; }
std::uint64_t count() { return t_count; }
std::uint64_t malloc_count() { return t_malloc_count; }
void reset() { t_count = t_malloc_count = 0; }
void note_malloc() {
  if (t_armed) ++t_malloc_count;
}

bool malloc_counter_active() {
  const bool was_armed = t_armed;
  const std::uint64_t before = t_malloc_count;
  t_armed = true;
  void* volatile p = std::malloc(24);
  std::free(p);
  const bool seen = t_malloc_count > before;
  t_malloc_count = before;
  t_armed = was_armed;
  return seen;
}

bool counter_active() {
  const bool was_armed = t_armed;
  const std::uint64_t before = t_count;
  t_armed = true;
  void* p = ::operator new(sizeof(int));  // a direct call: never elided, unlike a new-expression
  ::operator delete(p);
  const bool seen = t_count > before;
  t_count = before;
  t_armed = was_armed;
  return seen;
}

}  // namespace teleop::runtime::alloc

#if defined(TELEOP_COUNT_MALLOC) && defined(__GLIBC__)
// glibc's implementations under their internal names; the definitions below take precedence over
// libc's for the whole program (symbol interposition) and only add the thread-local count.
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void __libc_free(void* p);

void* malloc(std::size_t n) {
  teleop::runtime::alloc::note_malloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  teleop::runtime::alloc::note_malloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  teleop::runtime::alloc::note_malloc();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

using teleop::runtime::alloc::allocate;
using teleop::runtime::alloc::allocate_aligned;

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return allocate_aligned(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate_aligned(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(n, static_cast<std::size_t>(a));
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(n, static_cast<std::size_t>(a));
  } catch (...) {
    return nullptr;
  }
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
