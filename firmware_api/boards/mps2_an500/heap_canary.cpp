// Configure-time check of the no-heap link (no_heap_check.cmake): built with
// the image's startup code, linker script and --wrap options, once as is (it
// must link) and once with HANDPLAN_CANARY_USES_HEAP, calling every kind of
// allocation entry point (it must fail to link, naming each __wrap_ symbol).
#include <cstdlib>
#include <new>

#ifdef HANDPLAN_CANARY_USES_HEAP
struct _reent;
extern "C" void* _malloc_r(struct _reent*, std::size_t);
extern "C" void* aligned_alloc(std::size_t, std::size_t);

namespace {
struct alignas(64) Overaligned {
  char bytes[64];
};
}  // namespace
#endif

volatile const void* g_canary_sink = nullptr;

extern "C" int handplan_firmware_main() {
#ifdef HANDPLAN_CANARY_USES_HEAP
  void* p = std::malloc(16);
  g_canary_sink = p;
  std::free(p);
  // realloc of a live block (realloc(nullptr, n) would be folded into malloc).
  void* q = std::calloc(2, 8);
  g_canary_sink = q;
  g_canary_sink = std::realloc(q, 32);
  g_canary_sink = aligned_alloc(8, 16);
  g_canary_sink = _malloc_r(nullptr, 8);
  int* one = new int(1);
  g_canary_sink = one;
  delete one;
  int* many = new int[4];
  g_canary_sink = many;
  delete[] many;
  g_canary_sink = new (std::nothrow) int(2);
  Overaligned* big = new Overaligned;
  g_canary_sink = big;
  delete big;
#endif
  return g_canary_sink == nullptr ? 0 : 1;
}
