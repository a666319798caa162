// tests/common/seed.hpp — the seed of every random test: FXR_SEED from the environment when set,
// else the test's fallback; printed either way, so a failure can be replayed with
// FXR_SEED=<seed>.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fxr::test {

inline std::uint64_t test_seed(const std::string& test_name, std::uint64_t fallback) {
  std::uint64_t seed = fallback;
  if (const char* env = std::getenv("FXR_SEED")) seed = std::strtoull(env, nullptr, 0);
  std::printf("[seed] %s: FXR_SEED=%llu\n", test_name.c_str(),
              static_cast<unsigned long long>(seed));
  return seed;
}

// The same, named after the running GoogleTest test.
inline std::uint64_t test_seed(std::uint64_t fallback) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return test_seed(info ? std::string(info->test_suite_name()) + "." + info->name() : "?",
                   fallback);
}

}  // namespace fxr::test
