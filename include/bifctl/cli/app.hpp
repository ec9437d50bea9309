// The `bifctl` command line. Exit codes: 0 success, 1 numerical failure (with
// its reason), 2 bad input.
#pragma once

#include <iosfwd>

namespace bifctl {

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace bifctl
