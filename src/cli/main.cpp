#include <iostream>

#include "bifctl/cli/app.hpp"
#include "bifctl/cli/huge_page_heap.hpp"

int main(int argc, char** argv) {
  bifctl::UseHugePagesForTheHeap();
  return bifctl::RunCli(argc, argv, std::cout, std::cerr);
}
