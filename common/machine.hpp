#pragma once
// What this machine has, for the estimates that refuse or warn before the work starts.

namespace porepack::common {

/// Memory (bytes) above which a stage says what it will take before it starts (issue 15: nothing grows past
/// 8 GB without having said so).
inline constexpr double kAnnouncedMemoryBytes = 8e9;

/// Physical memory of this machine (bytes); 0 if unknown.
double physical_memory_bytes();

/// Cores this process may run on (its CPU affinity, which a container or `taskset` narrows); at least 1.
int usable_cores();

}  // namespace porepack::common
