// SPDX-License-Identifier: LGPL-2.1-or-later
// The roi property's box-list syntax: good strings, and every kind of bad one with its message;
// and the box arithmetic on boxes an upstream element may send, up to the ends of int.
#include <gtest/gtest.h>

#include <climits>

#include "colorhisttrack/boxlist.h"

using namespace cht;

TEST(BoxList, ParsesOneOrManyBoxes)
{
    std::string error;
    auto one = parseBoxList("100,120,40,80", &error);
    ASSERT_TRUE(one);
    ASSERT_EQ(one->size(), 1u);
    EXPECT_EQ((*one)[0], (Box{100, 120, 40, 80}));
    auto two = parseBoxList(" 100, 120 ,40,80 ; 300,200,30,60;", &error);
    ASSERT_TRUE(two);
    ASSERT_EQ(two->size(), 2u);
    EXPECT_EQ((*two)[1], (Box{300, 200, 30, 60}));
    auto none = parseBoxList("  ", &error);
    ASSERT_TRUE(none);
    EXPECT_TRUE(none->empty());
    // Negative corners parse; whether the box is in the frame is decided against the frame.
    EXPECT_TRUE(parseBoxList("-5,-5,20,20", &error));
    EXPECT_EQ(formatBoxList(*two), "100,120,40,80;300,200,30,60");
}

TEST(BoxList, RefusesMalformedStringsAndSaysWhy)
{
    struct Bad {
        const char *text;
        const char *message;
    };
    for (const Bad &b :
        {Bad{"1,2,3", "does not have the form"}, Bad{"1,2,3,4,5", "does not have the form"},
            Bad{"a,2,3,4", "x is not an integer"}, Bad{"1,2,3,4;5,b,6,7", "box 2"},
            Bad{"1,2,0,4", "must be positive"}, Bad{"1,2,3,-4", "must be positive"},
            Bad{"1,2,3,4;;", "box 2"}, Bad{"1.5,2,3,4", "x is not an integer"},
            // Defect: a number too large for a box said "not an integer".
            Bad{"99999999999,2,3,4", "x 99999999999 is out of range"},
            Bad{"2000000000,0,10,10", "x 2000000000 is out of range (-1073741823..1073741823)"},
            Bad{"0,0,10,99999999999999999999999",
                "height 99999999999999999999999 is out of range"}}) {
        std::string error;
        EXPECT_FALSE(parseBoxList(b.text, &error)) << b.text;
        EXPECT_NE(error.find(b.message), std::string::npos) << b.text << ": " << error;
    }
}

// Upstream ROI meta carries unsigned coordinates; a box near 2^31 reaches intersect() from
// seedTargets and the ROI walk. Defect: x + width overflowed int (UBSan: signed overflow), and
// the wrapped edge made a box at the far right look empty or span the frame.
TEST(BoxArithmetic, IntersectNearTheEndsOfIntDoesNotOverflow)
{
    const Box farRight{INT_MAX - 10, 5, 100, 10};
    const Box wide{0, 0, INT_MAX, 20};
    EXPECT_EQ(intersect(farRight, wide), (Box{INT_MAX - 10, 5, 10, 10}));
    EXPECT_EQ(intersect(wide, farRight), (Box{INT_MAX - 10, 5, 10, 10}));
    const Box frame{0, 0, 640, 480};
    EXPECT_TRUE(intersect(farRight, frame).empty());
    EXPECT_TRUE(intersect(Box{0, INT_MAX - 1, 10, INT_MAX}, frame).empty());
    EXPECT_EQ(intersect(Box{INT_MIN, INT_MIN, INT_MAX, INT_MAX}, Box{-5, -5, 10, 10}),
        (Box{-5, -5, 4, 4}));
    EXPECT_DOUBLE_EQ(overlap(farRight, frame), 0.0);
    EXPECT_GT(overlap(farRight, wide), 0.0);
}

TEST(BoxArithmetic, ExpandAndContainsSaturateInsteadOfWrapping)
{
    const Box grown = expand(Box{INT_MAX - 10, INT_MIN + 3, INT_MAX, 10}, 100);
    EXPECT_EQ(grown.x, INT_MAX - 110);
    EXPECT_EQ(grown.y, INT_MIN);
    EXPECT_EQ(grown.width, INT_MAX);
    EXPECT_EQ(grown.height, 210);
    EXPECT_FALSE(contains(Box{0, 0, 640, 480}, Box{INT_MAX - 10, 0, 100, 10}));
    EXPECT_TRUE(contains(Box{0, 0, INT_MAX, 10}, Box{INT_MAX - 10, 0, 10, 10}));
    EXPECT_EQ((Box{INT_MAX - 10, 0, 100, 10}).right(), INT_MAX);
    EXPECT_EQ((Box{0, INT_MAX, 10, INT_MAX}).bottom(), INT_MAX);
}
