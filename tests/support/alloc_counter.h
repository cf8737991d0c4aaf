// Counts heap allocations made through operator new in this test binary, so tests can assert
// that steady-state paths (decoding into an existing frame, framing) allocate nothing.
#pragma once

#include <cstdint>

namespace axis::test {

uint64_t allocation_count();

// Allocations made while the object lives.
class AllocationScope {
  public:
    AllocationScope() : start_(allocation_count()) {}
    uint64_t count() const { return allocation_count() - start_; }

  private:
    uint64_t start_;
};

} // namespace axis::test
