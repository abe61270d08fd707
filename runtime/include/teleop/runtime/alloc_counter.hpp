#pragma once
// Allocation counters: verify that the control loop allocates nothing on the heap.
// Linking this object (any use of the functions below pulls it in) replaces
//  * every global operator new/delete with malloc/free-based versions, and
//  * with glibc and TELEOP_COUNT_MALLOC (the default; off for sanitizer builds), malloc, calloc
//    and realloc themselves, forwarding to glibc's __libc_* functions, so C code (Cyclone DDS)
//    is seen too.
// On a thread that armed the counter each call is counted. Cost when not armed: one
// thread-local load per allocation.
#include <cstdint>

namespace teleop::runtime::alloc {

/// Start / stop counting the calling thread's operator new calls.
void arm();
void disarm();
/// operator new calls counted on the calling thread while it was armed (since the last reset()).
std::uint64_t count();
/// malloc/calloc/realloc calls counted likewise (0 and malloc_counter_active() false without
/// TELEOP_COUNT_MALLOC). operator new calls malloc, so they are counted here as well.
std::uint64_t malloc_count();
void reset();
/// True if the replacement is the operator new in use (an armed test allocation was counted).
bool counter_active();
/// True if malloc itself is counted (an armed test malloc was counted).
bool malloc_counter_active();

/// Counts allocations of the calling thread while alive (RAII arm/disarm).
class Scope {
 public:
  Scope() { arm(); }
  ~Scope() { disarm(); }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;
};

}  // namespace teleop::runtime::alloc
