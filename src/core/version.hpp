#pragma once
// Provenance of this build. The values are compile definitions of version.cpp alone and the
// git revision a header written at every build (CMakeLists.txt, scripts/git_revision.cmake), so
// a new git revision recompiles one file, not the library.
namespace granudiff {

const char* version_number();   // the project version, e.g. "0.1.0"
const char* git_revision();     // short hash of HEAD at build time, or "unknown"
const char* sundials_version(); // the SUNDIALS the build found
const char* build_target();     // GRANUDIFF_TARGET: "native" (-march=native) or "portable"

} // namespace granudiff
