#pragma once
// What this machine has, for the estimates that refuse or warn before the work starts.

namespace porepack::common {

/// Physical memory of this machine (bytes); 0 if unknown.
double physical_memory_bytes();

}  // namespace porepack::common
