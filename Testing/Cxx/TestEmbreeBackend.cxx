#include <gtest/gtest.h>
TEST(Placeholder, ToBeWritten) { FAIL() << "not written yet"; }
