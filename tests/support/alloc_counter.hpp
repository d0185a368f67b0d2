#pragma once
// Heap-allocation counter for tests that assert a real-time path does not allocate.
// Counts every replaceable global operator new AND every malloc call made by the statically
// linked ftmr code (Eigen allocates through malloc): test executables registered with
// `ftmr_add_test(... ALLOC_COUNTER)` link tests/support/alloc_counter.cpp with -Wl,--wrap=malloc.
namespace ftmr::test {
/// Number of counted allocations so far in this process.
long allocation_count();
}  // namespace ftmr::test
