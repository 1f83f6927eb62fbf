// Shared main for the Manifold_splines tests.
// A ctest entry whose every selected test was skipped (real data absent) exits with
// MS_TEST_SKIP_CODE, which ctest reports as "Skipped" instead of a silent pass.
#include "test_support.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace ms_test {

std::string data_dir()
{
  if(const char* env = std::getenv("MANIFOLD_SPLINES_DATA_DIR"))
    return env;
  return MS_DATA_DIR;
}

std::string data_file(const std::string& relative)
{
  const std::string dir = data_dir();
  if(dir.empty() || !std::filesystem::exists(dir + "/" + relative))
    return std::string();
  return dir + "/" + relative;
}

} // namespace ms_test

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  const ::testing::UnitTest& ut = *::testing::UnitTest::GetInstance();
  if(rc == 0 && ut.test_to_run_count() > 0 && ut.skipped_test_count() == ut.test_to_run_count()) {
    std::cout << "all selected tests skipped: real meshes not found (set MANIFOLD_SPLINES_DATA_DIR)\n";
    return MS_TEST_SKIP_CODE;
  }
  return rc;
}
