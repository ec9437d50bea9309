// The heap of the bifctl process in transparent huge pages, where the
// kernel grants them on request (THP "madvise" or "always"; Linux and glibc
// only). Each fresh 4 KB page costs a page fault, and on virtual machines
// with shadow page tables one costs about 10 us: a periodic-orbit run
// touches a few hundred of them (solver storage, orbits), a quarter of a
// short run's time. In 2 MB pages the same heap costs one or two faults.
// Called once, first thing in main; the library does not depend on it.
#pragma once

namespace bifctl {

struct HugePageHeap {
  bool advised = false;    // the heap's growth region asks for huge pages
  bool collapsed = false;  // and its first 2 MB already is one
};

// Moves the program break to a 2 MB boundary, makes malloc grow the heap
// 8 MB at a time (and serve large blocks from it, not from separate
// mappings, and keep what it frees), and asks for huge pages there
// (MADV_HUGEPAGE, and MADV_COLLAPSE for the first 2 MB, which malloc has
// touched already). Harmless where huge pages are not available: the heap
// then simply stays in 4 KB pages.
HugePageHeap UseHugePagesForTheHeap();

}  // namespace bifctl
