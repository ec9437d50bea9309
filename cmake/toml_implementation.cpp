// toml++'s implementation, compiled once (the library's sources include it
// with TOML_HEADER_ONLY=0); a static build (BIFCTL_STATIC) uses it
// header-only instead.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
