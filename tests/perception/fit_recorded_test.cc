#include <gtest/gtest.h>
TEST(FitRecordedTest, Placeholder) {}
