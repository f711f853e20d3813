// core_tests' own main(): libfuzzylite.so (Debian) exports a `main` of its command-line tool, which would
// otherwise be picked instead of gtest_main's when the fuzzylite library is linked.
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
