#!/usr/bin/python3
"""Writes the map seeds of the fuzz corpora from the shared maps (MAPS.md),
cropped small: ROS YAMLs as they are, 32 x 32 crops of the PGMs as P5, P2,
16-bit P5 and PNGs (grey 8, grey 16, grey+alpha, RGB, RGBA 16, palette with
tRNS, 1-bit, interlaced), and a 16 x 16 crop of the MovingAI room.
Usage: make_map_seeds.py SHARED_MAPS_DIR OUT_CORPUS_DIR"""
import os
import struct
import sys
import zlib


def read_pgm(path):
    data = open(path, "rb").read()
    tokens, pos = [], 2
    while len(tokens) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        tokens.append(int(data[pos:end]))
        pos = end
    width, height, _ = tokens
    raster = data[pos + 1:pos + 1 + width * height]
    return width, height, raster


def crop(width, raster, x0, y0, side):
    return [[raster[(y0 + y) * width + x0 + x] for x in range(side)] for y in range(side)]


def chunk(kind, payload):
    return (struct.pack(">I", len(payload)) + kind + payload +
            struct.pack(">I", zlib.crc32(kind + payload) & 0xffffffff))


def png(rows, bit_depth, color_type, pack, interlace=0, extra=b""):
    side = len(rows)
    raw = b""
    if interlace:
        # Adam7 passes, each row with filter byte 0.
        passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
        for x0, y0, dx, dy in passes:
            for y in range(y0, side, dy):
                xs = list(range(x0, side, dx))
                if xs:
                    raw += b"\0" + pack([rows[y][x] for x in xs])
    else:
        for row in rows:
            raw += b"\0" + pack(row)
    ihdr = struct.pack(">IIBBBBB", side, side, bit_depth, color_type, 0, 0, interlace)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra + chunk(b"IDAT", zlib.compress(raw, 9)) +
            chunk(b"IEND", b""))


def main():
    maps, out = sys.argv[1], sys.argv[2]
    for name in ["willow_garage/willow-2010-02-18-0.10.yaml", "uos_avz/avz.yaml", "nav2_warehouse/warehouse.yaml"]:
        text = open(os.path.join(maps, name), "rb").read()
        open(os.path.join(out, "ros_yaml", os.path.basename(name)), "wb").write(text)
    open(os.path.join(out, "ros_yaml", "quoted_scale.yaml"), "wb").write(
        b'mode: "scale"\nimage: "a b.png"\nresolution: 0.05\norigin: [-1.5, 2.0, 0.7]\nnegate: 1\n'
        b"occupied_thresh: 0.65\nfree_thresh: 0.196\n")

    width, height, raster = read_pgm(os.path.join(maps, "nav2_warehouse/warehouse.pgm"))
    rows = crop(width, raster, 430, 800, 32)
    flat = bytes(v for row in rows for v in row)
    image = os.path.join(out, "image")
    # The first byte of an image seed picks mode / negate (image_fuzzer.cc).
    open(os.path.join(image, "p5_trinary"), "wb").write(b"\0" + b"P5\n# CREATOR: GIMP\n32 32\n255\n" + flat)
    open(os.path.join(image, "p2_scale"), "wb").write(
        b"\1" + b"P2\n32 32\n255\n" + b"\n".join(b" ".join(b"%d" % v for v in row) for row in rows) + b"\n")
    wide = b"".join(struct.pack(">H", v * 257) for v in flat)
    open(os.path.join(image, "p5_16bit_raw"), "wb").write(b"\2" + b"P5\n32 32\n65535\n" + wide)
    width, height, raster = read_pgm(os.path.join(maps, "willow_garage/willow-2010-02-18-0.10.pgm"))
    rows = crop(width, raster, 250, 300, 32)
    seeds = {
        "png_grey8": png(rows, 8, 0, bytes),
        "png_grey16": png(rows, 16, 0, lambda r: b"".join(struct.pack(">H", v * 257) for v in r)),
        "png_grey_alpha": png(rows, 8, 4, lambda r: b"".join(bytes([v, 255 if v else 0]) for v in r)),
        "png_rgb": png(rows, 8, 2, lambda r: b"".join(bytes([v, v, v]) for v in r)),
        "png_rgba16": png(rows, 16, 6, lambda r: b"".join(struct.pack(">HHHH", v * 257, v * 257, v * 257, 65535)
                                                           for v in r)),
        "png_palette_trns": png([[0 if v < 100 else 1 if v < 220 else 2 for v in row] for row in rows], 8, 3,
                                bytes, extra=chunk(b"PLTE", bytes([0, 0, 0, 205, 205, 205, 254, 254, 254])) +
                                chunk(b"tRNS", bytes([255, 0, 255]))),
        "png_1bit": png([[1 if v > 128 else 0 for v in row] for row in rows], 1, 0,
                        lambda r: bytes(sum(b << (7 - i) for i, b in enumerate(r[k:k + 8])) for k in range(0, 32, 8))),
        "png_interlaced": png(rows, 8, 0, bytes, interlace=1),
        "png_text_chunk": png(rows, 8, 0, bytes, extra=chunk(b"tEXt", b"Comment\0cropped from willow")),
    }
    for index, (name, data) in enumerate(sorted(seeds.items())):
        open(os.path.join(image, name), "wb").write(bytes([index % 6]) + data)

    lines = open(os.path.join(maps, "movingai/room-64-64-16.map"), "rb").read().split(b"\n")
    body = [line[10:26] for line in lines[4:4 + 16]]
    open(os.path.join(out, "movingai", "room_crop.map"), "wb").write(
        b"type octile\nheight 16\nwidth 16\nmap\n" + b"\n".join(body) + b"\n")
    open(os.path.join(out, "movingai", "terrain_crlf.map"), "wb").write(
        b"type octile\r\nwidth 4\r\nheight 2\r\nmap\r\n.GST\r\n@OTW\r\n")


if __name__ == "__main__":
    main()
