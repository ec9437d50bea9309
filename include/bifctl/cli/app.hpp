// The `bifctl` command line. Exit codes: 0 success, 1 numerical failure (with
// its reason, also a result that reached the memory budget), 2 bad input
// (also arguments that are not UTF-8, a request that cannot fit into
// memory, and a standard output that cannot be written).
#pragma once

#include <iosfwd>

namespace bifctl {

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace bifctl
