// Why a file a user named cannot be opened, in words that say what to do:
// above all a name longer than the system allows (ENAMETOOLONG), which the
// C library reports only as "File name too long".
#pragma once

#include <string>

namespace bifctl {

// `error` is the errno of the failed open (or of a failed stat). For
// ENAMETOOLONG: which limit the name exceeds (a part of the path longer
// than NAME_MAX, or the whole path longer than PATH_MAX) and by how much;
// otherwise strerror's text.
std::string DescribeOpenFailure(const std::string& path, int error);

}  // namespace bifctl
