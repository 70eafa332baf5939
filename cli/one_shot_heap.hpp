// cli/one_shot_heap.hpp — the heap of a process that makes one rock and exits.
//
// Every page such a process touches is touched for the first time, and on the VMs we measure on
// a page fault costs about 5 µs: at iterations 7 rockgen took ~11,000 of them, more time than
// the generation. reserve_huge_page_heap() grows the heap once by the expected working set and
// asks for transparent huge pages over it (MADV_HUGEPAGE, which THP's default "madvise" mode
// honours), so the working set arrives in 2 MiB pages, one fault each. It changes no byte of
// the output; where the kernel refuses, malloc simply goes on as before.
#pragma once

#include <cstddef>

namespace rockgen {

// Reserves `bytes` (rounded to 2 MiB, at most 1 GiB) of heap for huge pages; call before the
// work, once. Only address space is taken: pages are still allocated when first written.
void reserve_huge_page_heap(std::size_t bytes);

}  // namespace rockgen
