#pragma once
// What produced an output: the program version and the commit it was built from (generated at build
// time from cmake/version.cpp.in). Its own small library, so the run driver and the command line
// both use it without depending on each other.

namespace isph {
/// Project version (CMake project version).
const char *version();
/// Git commit the build was made from ("<hash>[-dirty]" or "unknown").
const char *git_commit();
}  // namespace isph
