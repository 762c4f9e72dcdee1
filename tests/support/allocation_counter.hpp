// Counting heap allocations in a test or a benchmark: link the vecusim_allocation_counter
// target into the executable (it replaces the global operator new and delete, so the
// executable holds only tests that want that) and compare allocations() before and after
// the code under test.
#pragma once

namespace vecusim::test {

/// Calls of any replaceable global operator new (plain, array, nothrow) so far.
long allocations() noexcept;

}  // namespace vecusim::test
