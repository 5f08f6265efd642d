// Status and Result<T> (voxstore/status.h): messages with context, and the asserts that catch
// a misused Result in a build with assertions (CMAKE_BUILD_TYPE=Debug; .ci/run's Debug stage).
#include "voxstore/status.h"

#include <gtest/gtest.h>

#include <string>

namespace voxstore {
namespace {

TEST(StatusTest, ContextIsPrefixedToFailuresOnly) {
  EXPECT_EQ(Status::NotFound("no time step 7").WithContext("store s").message(), "store s: no time step 7");
  EXPECT_TRUE(Status::Ok().WithContext("store s").ok());
  EXPECT_EQ(Status::Ok().WithContext("store s").message(), "");
}

TEST(StatusTest, ResultHoldsAValueOrAFailure) {
  Result<std::string> value(std::string("bricks"));
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(*value, "bricks");
  Result<std::string> failure(Status::Corruption("chunk 17 checksum mismatch"));
  EXPECT_FALSE(failure.ok());
  EXPECT_EQ(failure.status().code(), Status::Code::kCorruption);
}

#ifdef NDEBUG
TEST(StatusDeathTest, ValueOfAFailureAborts) { GTEST_SKIP() << "built with NDEBUG: asserts are compiled out"; }
#else
TEST(StatusDeathTest, ValueOfAFailureAborts) {
  Result<int> failure(Status::NotFound("no time step 7"));
  EXPECT_DEATH((void)failure.value(), "ok\\(\\)");
  EXPECT_DEATH((void)Result<int>(Status::Ok()), "status_.ok\\(\\)");
}
#endif

}  // namespace
}  // namespace voxstore
