#include "src/core/version.hpp"

#include "git_revision.h" // GRANUDIFF_GIT_REVISION, written at build time (CMakeLists.txt)

namespace granudiff {

const char* version_number() {
  return GRANUDIFF_VERSION;
}
const char* git_revision() {
  return GRANUDIFF_GIT_REVISION;
}
const char* sundials_version() {
  return SUNDIALS_VERSION_STRING;
}
const char* build_target() {
  return GRANUDIFF_BUILD_TARGET;
}

} // namespace granudiff
