#pragma once
// Shared check: a filter fed a stream in two parts (the object copied between them, as a caller
// that keeps the state somewhere else would) gives the same bits as one uninterrupted run.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace qsmf::test {

template <class F, class R>
void expect_split_equals_whole(const F& f, const std::vector<R>& u, std::size_t cut) {
  F whole = f;
  std::vector<R> a;
  for (const R x : u) a.push_back(whole.step(x));
  F first = f;
  std::vector<R> b;
  for (std::size_t k = 0; k < cut; ++k) b.push_back(first.step(u[k]));
  F second = first;  // the whole state travels in the object
  for (std::size_t k = cut; k < u.size(); ++k) b.push_back(second.step(u[k]));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_TRUE(a[k] == b[k]) << "sample " << k;
  EXPECT_TRUE(whole.value() == second.value());
  EXPECT_TRUE(whole.derivative() == second.derivative());
}

}  // namespace qsmf::test
