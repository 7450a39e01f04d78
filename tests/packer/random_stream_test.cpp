// The rearrangement stream drawn ahead reads the numbers a RandomStream draws, from any position, beyond what was
// drawn too (a reader continues on a copy of the generator).
#include "packer/random_stream.hpp"

#include <gtest/gtest.h>

namespace porepack::packer {
namespace {

TEST(DrawnStream, ReadersGetTheStreamsNumbersFromAnyPositionAndBeyond) {
  RandomStream plain(7, Stream::rearrangement);
  std::vector<double> expected(300);
  for (auto& x : expected) x = plain.uniform();
  DrawnStream drawn(7, Stream::rearrangement);
  drawn.draw_until(100);
  for (std::uint64_t from : {0u, 37u, 99u, 100u, 150u}) {
    StreamReader r(drawn, from);
    for (std::uint64_t k = from; k < 300; ++k) ASSERT_EQ(r.uniform(), expected[k]) << "from " << from << ", number " << k;
    EXPECT_EQ(r.position(), 300u);
  }
  drawn.forget_before(60);
  drawn.draw_until(250);
  EXPECT_EQ(drawn.first(), 60u);
  StreamReader late(drawn, 60);
  for (std::uint64_t k = 60; k < 300; ++k) ASSERT_EQ(late.uniform(), expected[k]) << k;
  drawn.forget_before(1000);  // beyond what is held: nothing is kept, and drawing goes on where it stopped
  drawn.draw_until(1001);
  EXPECT_EQ(drawn.first(), 250u);
}

}  // namespace
}  // namespace porepack::packer
