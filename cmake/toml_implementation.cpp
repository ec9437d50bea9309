// toml++'s implementation, compiled once for the sanitized build
// (BIFCTL_SANITIZE; the library's sources include it with
// TOML_HEADER_ONLY=0 there). The release build uses it header-only.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
