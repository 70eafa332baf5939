// glibc malloc settings shared by rockd and rock_bench: keep large freed blocks in the process
// (no mmap per buffer, no trimming of the heap top), so buffers are reused without page faults.
#pragma once
#include <malloc.h>

inline void rock_tune_allocator() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}
