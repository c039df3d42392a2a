# SPDX-License-Identifier: LGPL-2.1-or-later
"""Lossless RGB PNG files without any imaging module (the bench tests' tiny sequences)."""
import struct
import zlib


def write_png(path, width, height, rows):
    """rows: `height` lists of 3 * `width` bytes (R, G, B per pixel)."""
    raw = b"".join(b"\0" + bytes(row) for row in rows)

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))

    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    data += chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(data)
