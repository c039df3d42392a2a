// SPDX-License-Identifier: LGPL-2.1-or-later
// Tile position and nibble encodings of the servo byte.
#include "colorhisttrack/tiles.h"

#include <algorithm>
#include <cmath>

namespace cht
{

const char *nibbleEncodingName(NibbleEncoding encoding)
{
    switch (encoding) {
    case NibbleEncoding::TwosComplement:
        return "twos-complement";
    case NibbleEncoding::SignMagnitude:
        return "sign-magnitude";
    case NibbleEncoding::Offset:
        return "offset";
    }
    return "unknown";
}

std::optional<NibbleEncoding> nibbleEncodingFromName(std::string_view name)
{
    for (NibbleEncoding e :
        {NibbleEncoding::TwosComplement, NibbleEncoding::SignMagnitude, NibbleEncoding::Offset})
        if (name == nibbleEncodingName(e))
            return e;
    return std::nullopt;
}

Tile tileOf(double x, double y, int width, int height, const TileGrid &grid)
{
    auto index = [](double v, int size, int tiles) {
        if (size <= 0 || tiles <= 0)
            return 0;
        const int i = static_cast<int>(std::floor(v * tiles / size));
        return std::clamp(i, 0, tiles - 1);
    };
    return Tile{index(x, width, grid.tilesX), index(y, height, grid.tilesY)};
}

int deviation(int index, int tiles)
{
    return index - tiles / 2;
}

std::uint8_t encodeNibble(int deviation, NibbleEncoding encoding)
{
    switch (encoding) {
    case NibbleEncoding::TwosComplement:
        return static_cast<std::uint8_t>(std::clamp(deviation, -8, 7) & 0x0F);
    case NibbleEncoding::SignMagnitude: {
        const int d = std::clamp(deviation, -7, 7);
        return static_cast<std::uint8_t>((d < 0 ? 0x08 : 0x00) | std::abs(d));
    }
    case NibbleEncoding::Offset:
        return static_cast<std::uint8_t>(std::clamp(deviation, -7, 8) + 7);
    }
    return 0;
}

int decodeNibble(std::uint8_t nibble, NibbleEncoding encoding)
{
    nibble &= 0x0F;
    switch (encoding) {
    case NibbleEncoding::TwosComplement:
        return nibble >= 8 ? nibble - 16 : nibble;
    case NibbleEncoding::SignMagnitude:
        return (nibble & 0x08) ? -(nibble & 0x07) : (nibble & 0x07);
    case NibbleEncoding::Offset:
        return nibble - 7;
    }
    return 0;
}

std::uint8_t tileByte(const Tile &tile, const ServoConfig &config)
{
    int dx = deviation(tile.column, config.grid.tilesX);
    int dy = deviation(tile.row, config.grid.tilesY);
    if (config.invertX)
        dx = -dx;
    if (config.invertY)
        dy = -dy;
    return static_cast<std::uint8_t>(
        (encodeNibble(dy, config.encoding) << 4) | encodeNibble(dx, config.encoding));
}

std::uint8_t centreByte(const ServoConfig &config)
{
    return static_cast<std::uint8_t>(
        (encodeNibble(0, config.encoding) << 4) | encodeNibble(0, config.encoding));
}

} // namespace cht
