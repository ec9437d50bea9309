#include <iostream>

#include "bifctl/cli/app.hpp"

int main(int argc, char** argv) { return bifctl::RunCli(argc, argv, std::cout, std::cerr); }
