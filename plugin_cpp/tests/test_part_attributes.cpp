// What a sparsified point inherits from its part (part_attributes.h): the source's row, or the
// part's mean shaped by its kind.
#include <gtest/gtest.h>

#include <stdexcept>

#include "part_attributes.h"

using mf::AttributeKind;
using mf::MatrixXdR;

TEST(PartAttributes, NearestTakesTheSourceRowAsIs) {
  MatrixXdR A(4, 2);
  A << 1, 2, 3, 4, 5, 6, 7, 8;
  const MatrixXdR out = mf::part_attributes(A, AttributeKind::Direction, {0, 0, 1, 1}, {1, 3}, true);
  ASSERT_EQ(out.rows(), 2);
  EXPECT_EQ(out(0, 0), 3);  // not normalised: a source's own normal is kept
  EXPECT_EQ(out(1, 1), 8);
}

TEST(PartAttributes, MeansByKind) {
  MatrixXdR N(3, 3), C(3, 4), Q(3, 1);
  N << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  C << 0, 255, 10, 255, 1, 255, 11, 255, 200, 0, 0, 255;
  Q << 1, 2, 10;
  const std::vector<int> labels{0, 0, 1}, sources{0, 2};
  const MatrixXdR n = mf::part_attributes(N, AttributeKind::Direction, labels, sources, false);
  EXPECT_NEAR(n(0, 0), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(n.row(0).norm(), 1, 1e-15);
  EXPECT_EQ(n(0, 2), 0);
  const MatrixXdR c = mf::part_attributes(C, AttributeKind::Color, labels, sources, false);
  EXPECT_EQ(c(0, 0), 0);   // 0.5 rounds to even, as numpy's round
  EXPECT_EQ(c(0, 2), 10);  // 10.5 too
  EXPECT_EQ(c(1, 0), 200);
  const MatrixXdR q = mf::part_attributes(Q, AttributeKind::Scalar, labels, sources, false);
  EXPECT_EQ(q(0, 0), 1.5);
  EXPECT_EQ(q(1, 0), 10);
  // A zero mean normal stays zero (opposite normals cancel), not NaN.
  MatrixXdR O(2, 3);
  O << 0, 0, 1, 0, 0, -1;
  const MatrixXdR z = mf::part_attributes(O, AttributeKind::Direction, {0, 0}, {0}, false);
  EXPECT_TRUE(z.isZero(0));
}

TEST(PartAttributes, BadLabelsOrSourcesThrow) {
  const MatrixXdR A = MatrixXdR::Ones(3, 1);
  EXPECT_THROW(mf::part_attributes(A, AttributeKind::Scalar, {0, 0}, {0}, false), std::invalid_argument);
  EXPECT_THROW(mf::part_attributes(A, AttributeKind::Scalar, {0, 0, 2}, {0, 1}, false), std::invalid_argument);
  EXPECT_THROW(mf::part_attributes(A, AttributeKind::Scalar, {0, 0, 0}, {3}, true), std::invalid_argument);
  EXPECT_THROW(mf::attribute_kind("colour"), std::invalid_argument);
}
