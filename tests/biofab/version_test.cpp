#include "biofab/version.h"
#include <gtest/gtest.h>
TEST(Version, IsSemantic) { EXPECT_EQ(biofab::version(), "0.1.0"); }
