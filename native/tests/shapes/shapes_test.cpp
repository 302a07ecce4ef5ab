#include "fixtures/shapes.h"

#include <gtest/gtest.h>

namespace fx = segtransfer::fixtures;

TEST(Shapes, Smoke) {
    const fx::Shape s = fx::make_shape({});
    EXPECT_GT(s.soup.sizes.size(), 0u);
}
