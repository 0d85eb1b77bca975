// did_you_mean: closest candidate by optimal-string-alignment distance,
// case-insensitive, accepted when the distance is at most max(2, len/3).
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/scene.hpp>

#include <gtest/gtest.h>

namespace {
using wetbed::did_you_mean;

TEST(DidYouMean, OneTypoOfEachKind) {
  const std::vector<std::string> c{"willett", "rabinovich", "beetstra", "koch_hill"};
  EXPECT_EQ(did_you_mean("rabinovic", c), "rabinovich");    // deletion
  EXPECT_EQ(did_you_mean("rabinovichh", c), "rabinovich");  // insertion
  EXPECT_EQ(did_you_mean("rabinavich", c), "rabinovich");   // substitution
  EXPECT_EQ(did_you_mean("rabinovihc", c), "rabinovich");   // transposition counts once
  EXPECT_EQ(did_you_mean("BEETSTRA", c), "beetstra");       // case-insensitive
  EXPECT_EQ(did_you_mean("Koch-Hill", c), "koch_hill");
}

TEST(DidYouMean, ThresholdIsMaxOfTwoAndAThirdOfTheLength) {
  // "abcdef": len 6, limit max(2, 2) = 2
  EXPECT_EQ(did_you_mean("abcdef", {"abcdxy"}), "abcdxy");  // distance 2
  EXPECT_EQ(did_you_mean("abcdef", {"abcxyz"}), "");        // distance 3
  // "abcdefghijkl": len 12, limit 4
  EXPECT_EQ(did_you_mean("abcdefghijkl", {"abcdefghwxyz"}), "abcdefghwxyz");  // 4
  EXPECT_EQ(did_you_mean("abcdefghijkl", {"abcdefgvwxyz"}), "");              // 5
  // short words still allow two edits
  EXPECT_EQ(did_you_mean("k", {"kn"}), "kn");
  EXPECT_EQ(did_you_mean("ab", {"xyz"}), "");
}

TEST(DidYouMean, ClosestWinsTiesGoToTheFirst) {
  EXPECT_EQ(did_you_mean("vtkk", {"vtx", "vtk"}), "vtk");  // 1 beats 2
  EXPECT_EQ(did_you_mean("ab", {"ax", "ay"}), "ax");       // tie: first
  EXPECT_EQ(did_you_mean("anything", {}), "");
}

}  // namespace
