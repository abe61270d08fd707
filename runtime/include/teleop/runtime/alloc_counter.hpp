#pragma once
// Counting global operator new: verifies that the control loop makes no C++ heap allocation.
// Linking this object (any use of the functions below pulls it in) replaces every global
// operator new/delete of the program with malloc/free-based versions that, on a thread that
// armed the counter, count the allocations. Cost when not armed: one thread-local load.
// It counts C++ allocations only (operator new); C code (Cyclone DDS) calling malloc is not seen.
#include <cstdint>

namespace teleop::runtime::alloc {

/// Start / stop counting the calling thread's operator new calls.
void arm();
void disarm();
/// Allocations counted on the calling thread while it was armed (since the last reset()).
std::uint64_t count();
void reset();
/// True if the replacement is the operator new in use (an armed test allocation was counted).
bool counter_active();

/// Counts allocations of the calling thread while alive (RAII arm/disarm).
class Scope {
 public:
  Scope() { arm(); }
  ~Scope() { disarm(); }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;
};

}  // namespace teleop::runtime::alloc
