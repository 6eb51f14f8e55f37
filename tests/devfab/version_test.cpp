#include "devfab/version.h"
#include <gtest/gtest.h>
TEST(Version, IsSemantic) { EXPECT_EQ(devfab::version(), "0.1.0"); }
