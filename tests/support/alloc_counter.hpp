// Counts every heap allocation the process makes while a CountAllocations
// scope is open: C++ operator new (all forms) and C malloc/calloc/realloc/
// aligned_alloc/posix_memalign/memalign, libccd's included (it calls the
// process's malloc). Normal builds replace those functions; sanitizer builds
// use ASan's allocator hooks (__sanitizer_install_malloc_and_free_hooks).
#pragma once

namespace handplan::test {

// True when counting really works in this build (a test that relies on it
// fails loudly otherwise instead of passing vacuously).
bool allocation_counting_available();

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  // Allocations since the scope opened.
  long count() const;

 private:
  long start_;
};

// Allocations counted so far in all scopes (for the self-test).
long total_counted_allocations();

}  // namespace handplan::test
