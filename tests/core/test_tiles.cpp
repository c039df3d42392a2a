// SPDX-License-Identifier: LGPL-2.1-or-later
// The servo tile byte: every tile of the 15x15 grid in every encoding, inversion, saturation
// and even tile counts, against a table written out by hand.
#include <gtest/gtest.h>

#include "colorhisttrack/tiles.h"

using namespace cht;

TEST(Tiles, TileOfAPoint)
{
    const TileGrid grid{15, 15};
    EXPECT_EQ(tileOf(0, 0, 360, 288, grid).column, 0);
    EXPECT_EQ(tileOf(359.9, 287.9, 360, 288, grid).column, 14);
    EXPECT_EQ(tileOf(359.9, 287.9, 360, 288, grid).row, 14);
    EXPECT_EQ(tileOf(180, 144, 360, 288, grid).column, 7); // the centre tile
    EXPECT_EQ(tileOf(180, 144, 360, 288, grid).row, 7);
    EXPECT_EQ(tileOf(23.99, 0, 360, 288, grid).column, 0); // 360 / 15 = 24 px per tile
    EXPECT_EQ(tileOf(24, 0, 360, 288, grid).column, 1);
    EXPECT_EQ(tileOf(-50, 1000, 360, 288, grid).column, 0); // clamped
    EXPECT_EQ(tileOf(-50, 1000, 360, 288, grid).row, 14);
}

TEST(Tiles, NibbleTables)
{
    // deviation -> nibble for -8..8, by hand.
    const int twos[17]
        = {0x8, 0x9, 0xA, 0xB, 0xC, 0xD, 0xE, 0xF, 0x0, 0x1, 0x2, 0x3, 0x4, 0x5, 0x6, 0x7, 0x7};
    const int sign[17]
        = {0xF, 0xF, 0xE, 0xD, 0xC, 0xB, 0xA, 0x9, 0x0, 0x1, 0x2, 0x3, 0x4, 0x5, 0x6, 0x7, 0x7};
    const int offset[17]
        = {0x0, 0x0, 0x1, 0x2, 0x3, 0x4, 0x5, 0x6, 0x7, 0x8, 0x9, 0xA, 0xB, 0xC, 0xD, 0xE, 0xF};
    for (int d = -8; d <= 8; ++d) {
        EXPECT_EQ(encodeNibble(d, NibbleEncoding::TwosComplement), twos[d + 8]) << d;
        EXPECT_EQ(encodeNibble(d, NibbleEncoding::SignMagnitude), sign[d + 8]) << d;
        EXPECT_EQ(encodeNibble(d, NibbleEncoding::Offset), offset[d + 8]) << d;
    }
    // Saturation far out.
    EXPECT_EQ(encodeNibble(100, NibbleEncoding::TwosComplement), 0x7);
    EXPECT_EQ(encodeNibble(-100, NibbleEncoding::TwosComplement), 0x8);
    EXPECT_EQ(encodeNibble(-100, NibbleEncoding::SignMagnitude), 0xF);
    EXPECT_EQ(encodeNibble(100, NibbleEncoding::Offset), 0xF);
    // Decoding inverts encoding on each range.
    for (int d = -8; d <= 7; ++d)
        EXPECT_EQ(decodeNibble(encodeNibble(d, NibbleEncoding::TwosComplement),
                      NibbleEncoding::TwosComplement),
            d);
    for (int d = -7; d <= 7; ++d)
        EXPECT_EQ(decodeNibble(encodeNibble(d, NibbleEncoding::SignMagnitude),
                      NibbleEncoding::SignMagnitude),
            d);
    for (int d = -7; d <= 8; ++d)
        EXPECT_EQ(decodeNibble(encodeNibble(d, NibbleEncoding::Offset), NibbleEncoding::Offset), d);
}

TEST(Tiles, EveryTileOfTheGridInEveryEncoding)
{
    for (NibbleEncoding e :
        {NibbleEncoding::TwosComplement, NibbleEncoding::SignMagnitude, NibbleEncoding::Offset})
        for (bool invX : {false, true})
            for (bool invY : {false, true}) {
                ServoConfig cfg{{15, 15}, e, invX, invY};
                for (int row = 0; row < 15; ++row)
                    for (int col = 0; col < 15; ++col) {
                        const std::uint8_t b = tileByte(Tile{col, row}, cfg);
                        const int dx = (col - 7) * (invX ? -1 : 1);
                        const int dy = (row - 7) * (invY ? -1 : 1);
                        EXPECT_EQ(decodeNibble(b & 0x0F, e), dx);
                        EXPECT_EQ(decodeNibble(b >> 4, e), dy);
                    }
            }
    // Fig. 7 style examples, two's complement: up-left corner is (-7, -7) -> 0x99.
    ServoConfig cfg;
    EXPECT_EQ(tileByte(Tile{0, 0}, cfg), 0x99);
    EXPECT_EQ(tileByte(Tile{14, 14}, cfg), 0x77);
    EXPECT_EQ(tileByte(Tile{7, 7}, cfg), 0x00);
    EXPECT_EQ(tileByte(Tile{10, 5}, cfg), 0xE3); // 3 right, 2 up
    EXPECT_EQ(centreByte(cfg), 0x00);
    cfg.encoding = NibbleEncoding::Offset;
    EXPECT_EQ(tileByte(Tile{10, 5}, cfg), 0x5A); // the tile indices themselves
    EXPECT_EQ(centreByte(cfg), 0x77);
    cfg.encoding = NibbleEncoding::SignMagnitude;
    EXPECT_EQ(tileByte(Tile{10, 5}, cfg), 0xA3);
}

TEST(Tiles, EvenAndLargeGrids)
{
    // 16 tiles: deviations -8..7; tile 8 (right of the centre line) is 0.
    EXPECT_EQ(deviation(8, 16), 0);
    EXPECT_EQ(deviation(0, 16), -8);
    EXPECT_EQ(deviation(15, 16), 7);
    // 31 tiles saturate at the nibble's range.
    ServoConfig cfg{{31, 31}, NibbleEncoding::TwosComplement, false, false};
    EXPECT_EQ(tileByte(Tile{30, 0}, cfg), 0x87); // +15 -> 7, -15 -> -8
}
