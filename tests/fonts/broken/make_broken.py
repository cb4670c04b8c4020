#!/usr/bin/env python3
"""Writes the broken fonts of this folder from the fonts in ../outline (standard library only).

    python3 tests/fonts/broken/make_broken.py
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUTLINE = os.path.join(HERE, "..", "outline")


def source(name):
    with open(os.path.join(OUTLINE, name), "rb") as f:
        return bytearray(f.read())


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(bytes(data))


def table_records(data):
    """(record offset, tag) of each table record of an sfnt."""
    count = struct.unpack(">H", data[4:6])[0]
    return [(12 + 16 * i, bytes(data[12 + 16 * i:16 + 16 * i])) for i in range(count)]


def main():
    write("empty.ttf", b"")
    write("random-bytes.ttf", random.Random(1).randbytes(4096))
    ecolier = source("Ecolier-court.ttf")
    write("Ecolier-court-first-2KB.ttf", ecolier[:2048])
    # Table directory: every record's offset points far beyond the end of the file.
    broken = bytearray(ecolier)
    for at, _ in table_records(broken):
        broken[at + 8:at + 12] = struct.pack(">I", 0x7FFF0000)
    write("Ecolier-court-bad-table-offsets.ttf", broken)
    # The cmap record renamed: a font with outlines but no character map.
    broken = bytearray(ecolier)
    for at, tag in table_records(broken):
        if tag == b"cmap":
            broken[at:at + 4] = b"cmaq"
    write("Ecolier-court-no-cmap.ttf", broken)
    # The glyf table's bytes zeroed: glyphs mapped, but none has an outline.
    broken = bytearray(ecolier)
    for at, tag in table_records(broken):
        if tag == b"glyf":
            offset, length = struct.unpack(">II", broken[at + 8:at + 16])
            broken[offset:offset + length] = bytes(length)
    write("Ecolier-court-glyf-zeroed.ttf", broken)
    # A collection header claiming 2^32 - 1 faces in a 16-byte file.
    write("collection-too-many-faces.ttc", b"ttcf\x00\x01\x00\x00\xff\xff\xff\xff\x00\x00\x00\x0c")


if __name__ == "__main__":
    main()
