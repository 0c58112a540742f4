// The Result propagation macros of error.h: an error goes up unchanged, a value comes through,
// the expression is evaluated once.
#include "povcodec/error.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace povcodec {
namespace {

Result<int> parse(bool ok, int* calls) {
  ++*calls;
  if (!ok) return failAt("in.map", 17, "bad byte");
  return 42;
}

Result<void> check(bool ok, int* calls) {
  ++*calls;
  if (!ok) return fail("out.map", "cannot write");
  return {};
}

Result<int> twice(bool ok, int* calls) {
  POVCODEC_ASSIGN_OR_RETURN(const int v, parse(ok, calls));
  return 2 * v;
}

Result<std::string> checked(bool ok, int* calls) {
  POVCODEC_RETURN_IF_ERROR(check(ok, calls));
  POVCODEC_RETURN_IF_ERROR(parse(true, calls));  // a Result<int>: its value is dropped
  return std::string("checked");
}

Result<std::unique_ptr<int>> owned() {
  return std::make_unique<int>(7);
}

Result<int> assignsExisting(int* calls) {
  int v = 0;
  POVCODEC_ASSIGN_OR_RETURN(v, parse(true, calls));
  POVCODEC_ASSIGN_OR_RETURN(v, parse(true, calls));  // twice in one scope: distinct temporaries
  return v + 1;
}

TEST(ResultMacros, AssignOrReturnPassesTheValueOn) {
  int calls = 0;
  auto r = twice(true, &calls);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(*r, 84);
  EXPECT_EQ(calls, 1);
}

TEST(ResultMacros, AssignOrReturnForwardsTheErrorUnchanged) {
  int calls = 0;
  auto r = twice(false, &calls);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().path, "in.map");
  EXPECT_EQ(r.error().offset, 17u);
  EXPECT_EQ(r.error().message, "bad byte");
  EXPECT_EQ(calls, 1);
}

TEST(ResultMacros, AssignOrReturnMovesAMoveOnlyValue) {
  auto f = []() -> Result<int> {
    POVCODEC_ASSIGN_OR_RETURN(std::unique_ptr<int> p, owned());
    return *p;
  };
  auto r = f();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(*r, 7);
}

TEST(ResultMacros, AssignOrReturnAssignsAnExistingVariable) {
  int calls = 0;
  auto r = assignsExisting(&calls);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(*r, 43);
  EXPECT_EQ(calls, 2);
}

TEST(ResultMacros, ReturnIfErrorContinuesOnSuccess) {
  int calls = 0;
  auto r = checked(true, &calls);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(*r, "checked");
  EXPECT_EQ(calls, 2);
}

TEST(ResultMacros, ReturnIfErrorForwardsTheErrorAndStops) {
  int calls = 0;
  auto r = checked(false, &calls);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().describe(), "out.map: cannot write");
  EXPECT_EQ(calls, 1);  // the second check never ran
}

}  // namespace
}  // namespace povcodec
