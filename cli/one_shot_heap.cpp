#include "one_shot_heap.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

namespace rockgen {

void reserve_huge_page_heap(std::size_t bytes) {
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  bytes = std::min<std::size_t>(bytes, std::size_t{1} << 30);
  // Everything below glibc's largest mmap threshold (32 MiB) comes from the heap, and the heap
  // never shrinks: a freed buffer's pages are reused, not returned and faulted in again.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Grow the heap top by `bytes` with one allocation (volatile: a malloc/free pair the compiler
  // can see through is removed), then mark the whole 2 MiB-aligned part of it.
  mallopt(M_TOP_PAD, static_cast<int>(bytes));
  const auto low = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* volatile probe = std::malloc(1 << 20);
  std::free(probe);
  mallopt(M_TOP_PAD, 0);
  const auto high = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t begin = (low + kHugePage - 1) & ~(kHugePage - 1), end = high & ~(kHugePage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace rockgen
