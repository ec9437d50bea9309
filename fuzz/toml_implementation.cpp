// toml++'s implementation, compiled once for the fuzz targets (the library
// sources include it with TOML_HEADER_ONLY=0 here, which compiles faster
// than header-only in every file that includes it).
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
