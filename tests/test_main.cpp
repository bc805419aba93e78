// main() of every unit test executable: the kinds of every chapter are
// registered before any test reads a scenario, as in the executables.
#include <gtest/gtest.h>

#include "chapters/all.hpp"

int main(int argc, char** argv) {
  resbed::chapters::register_all();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
