// FixedString: inline storage, truncation at the bound, comparison with text.
#include "server/realtime/fixed_string.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <type_traits>

namespace fuzzynav::server::realtime {
namespace {

TEST(FixedString, HoldsTextUpToItsBoundAndTruncatesBeyond) {
  FixedString<4> s("ab");
  EXPECT_EQ(s.view(), "ab");
  EXPECT_EQ(s.size(), 2U);
  EXPECT_FALSE(s.empty());
  EXPECT_TRUE(s == std::string_view("ab"));
  s.assign("abcdef");
  EXPECT_EQ(s.view(), "abcd");
  EXPECT_EQ(std::string(s.c_str()), "abcd");  // NUL-terminated
  EXPECT_TRUE(FixedString<4>().empty());
  EXPECT_TRUE(FixedString<4>("xy") == FixedString<4>("xy"));
  static_assert(std::is_trivially_copyable_v<FixedString<63>>);
}

}  // namespace
}  // namespace fuzzynav::server::realtime
