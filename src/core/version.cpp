#include "src/core/version.hpp"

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
