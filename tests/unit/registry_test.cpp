// The registry's name list (used to build codecs lazily) matches the codecs it builds.
#include <gtest/gtest.h>

#include <set>

#include "povcodec/codec.h"

namespace povcodec {
namespace {

TEST(Registry, NamesMatchTheCodecsBuilt) {
  const auto names = codecNames();
  const auto& all = codecRegistry();
  ASSERT_EQ(names.size(), all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(names[i], all[i]->name());
    EXPECT_EQ(findCodec(names[i]), all[i]);
  }
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_EQ(findCodec("no-such-codec"), nullptr);
}

}  // namespace
}  // namespace povcodec
