// The heap of the bifctl process in transparent huge pages, where the
// kernel grants them on request (THP "madvise" or "always"; Linux and glibc
// only). Each fresh 4 KB page costs a page fault, and on virtual machines
// with shadow page tables one costs about 10 us: a periodic-orbit run
// touches a few hundred of them (solver storage, orbits), a quarter of a
// short run's time. In 2 MB pages the same heap costs one or two faults.
// Called once, first thing in main, before any thread starts (it changes
// malloc's settings for the whole process); the library does not depend on
// it.
#pragma once

namespace bifctl {

struct HugePageHeapStatus {
  bool grown = false;      // malloc grew the heap from the 2 MB boundary
  bool advised = false;    // and that region asks for huge pages
  bool collapsed = false;  // and its first 2 MB already is one
};

// Moves the program break to a 2 MB boundary, makes malloc grow the heap
// 8 MB at a time (and serve blocks of up to 16 MB from it, not from separate
// mappings, and keep what it frees), and asks for huge pages in the first
// such growth, about 9 MB (MADV_HUGEPAGE, and MADV_COLLAPSE for its first
// 2 MB, which malloc has touched already; synchronous, a fraction of a
// millisecond when the kernel has a free huge page). Later growth stays in
// 4 KB pages. Where any step is not available the heap simply stays in
// 4 KB pages, with malloc's defaults if it did not grow.
HugePageHeapStatus UseHugePagesForTheHeap();

}  // namespace bifctl
