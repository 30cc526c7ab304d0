// Where tests find the repository and the shared maps. ctest runs every test
// with RELAYPLAN_SOURCE_DIR set to the repository top; the shared folder sits
// beside the checkout (../shared), or wherever RELAYPLAN_SHARED_DIR points.
#ifndef RELAYPLAN_TESTS_TESTING_PATHS_H_
#define RELAYPLAN_TESTS_TESTING_PATHS_H_

#include <cstdlib>
#include <string>

namespace relayplan::testing {

inline std::string SourceDir() {
  const char* dir = std::getenv("RELAYPLAN_SOURCE_DIR");
  return dir != nullptr ? std::string(dir) : std::string(".");
}

inline std::string SharedDir() {
  const char* dir = std::getenv("RELAYPLAN_SHARED_DIR");
  return dir != nullptr ? std::string(dir) : SourceDir() + "/../shared";
}

inline std::string SharedMapsDir() { return SharedDir() + "/maps"; }

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_TESTING_PATHS_H_
