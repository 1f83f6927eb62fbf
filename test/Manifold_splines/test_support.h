// Helpers shared by the test executables.
#ifndef MS_TEST_SUPPORT_H
#define MS_TEST_SUPPORT_H
#include <gtest/gtest.h>
#include <string>

namespace ms_test {
/// Folder of the real meshes (`shared/data`), empty when absent.
std::string data_dir();
/// Full path of `relative` inside data_dir(), or an empty string when it does not exist.
std::string data_file(const std::string& relative);
} // namespace ms_test

/// Skips the current test with a clear message when a real mesh is not available.
#define MS_REQUIRE_DATA_FILE(var, relative)                                              \
  const std::string var = ms_test::data_file(relative);                                   \
  if(var.empty()) GTEST_SKIP() << "real mesh '" << relative << "' not found under '"     \
                               << ms_test::data_dir() << "' (set MANIFOLD_SPLINES_DATA_DIR)"

#endif
