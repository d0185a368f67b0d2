#pragma once
namespace ftmr::test {
/// Number of global operator new calls so far in this process (alloc_counter.cpp).
long allocation_count();
}  // namespace ftmr::test
