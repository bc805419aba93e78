// main() of every unit test executable: the kinds of every chapter are
// registered before any test reads a scenario, as in the executables.
//
// Each test process also gets a temporary directory of its own (TMPDIR, which
// std::filesystem::temp_directory_path() and the programs a test starts
// read), removed when the tests end: tools/run-tests.sh runs the suite in
// parallel (ctest -j), and tests write files of fixed names there.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  ::testing::InitGoogleTest(&argc, argv);
  std::string pattern = (std::filesystem::temp_directory_path() / "resbed-unit-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr || ::setenv("TMPDIR", pattern.c_str(), 1) != 0) {
    std::cerr << "cannot make a private temporary directory from " << pattern << "\n";
    return 1;
  }
  const int result = RUN_ALL_TESTS();
  std::error_code ignored;
  std::filesystem::remove_all(pattern, ignored);
  return result;
}
