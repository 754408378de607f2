// popcount32 against the standard library's count, and the no-init allocator's contract.
#include <gtest/gtest.h>

#include <bit>
#include <random>
#include <vector>

#include "hexflow/engine/bits.h"
#include "hexflow/engine/no_init_allocator.h"

namespace hexflow {
namespace {

TEST(Bits, Popcount32EqualsStdPopcount) {
  static_assert(popcount32(0) == 0 && popcount32(0xffffffffu) == 32 && popcount32(0x80000001u) == 2);
  for (std::uint32_t x = 0; x < (1u << 16); ++x) ASSERT_EQ(popcount32(x), std::popcount(x)) << x;
  std::mt19937 rng(1);
  for (int i = 0; i < 100000; ++i) {
    const auto x = static_cast<std::uint32_t>(rng());
    ASSERT_EQ(popcount32(x), std::popcount(x)) << x;
  }
}

struct Plain {
  int a = 7;
  double b = 1.5;
};

TEST(NoInitAllocator, ConstructsWithArgumentsAndCopiesLikeAVector) {
  std::vector<Plain, NoInitAllocator<Plain>> v(3);  // elements left as allocated: assign before use
  for (auto& p : v) p = Plain{1, 2.0};
  v.push_back(Plain{});  // an element made from a value keeps it
  EXPECT_EQ(v.back().a, 7);
  v.emplace_back(Plain{3, 4.0});
  EXPECT_EQ(v.back().a, 3);
  const auto w = v;
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w[0].a, 1);
  EXPECT_EQ(w[3].b, 1.5);
}

}  // namespace
}  // namespace hexflow
