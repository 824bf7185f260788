#include "mpsph/core/version.hpp"

#include "mpsph_git_version.hpp"  // generated at build time (cmake/git_version.cmake)

namespace mpsph {
std::string version() { return MPSPH_VERSION; }
std::string git_commit() { return MPSPH_GIT_COMMIT; }
std::string git_date() { return MPSPH_GIT_DATE; }
}  // namespace mpsph
