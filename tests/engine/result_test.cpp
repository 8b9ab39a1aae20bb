#include "needlesteer/engine/result.hpp"

#include <gtest/gtest.h>

namespace ne = needlesteer::engine;

TEST(Result, CarriesValueOrMessage) {
  ne::Result<int> good = 42;
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 42);
  ne::Result<int> bad = ne::makeError("element 7 is degenerate");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "element 7 is degenerate");
  ne::Status st = ne::makeError("nu must be in (-1, 0.5)");
  EXPECT_FALSE(st.ok());
  EXPECT_TRUE(ne::Status::success().ok());
}
