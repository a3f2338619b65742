#!/usr/bin/env python3
"""Checks a headless-Chromium screenshot of an HTML page of simcar (report.html, envelope.html):
each plot's canvas, at the rectangles the page's script reported, must not be
blank: enough pixels differ from the white background, and some are in colour (the series;
the page's grid, ticks and text are grey or black).

Usage: check_page_png.py PNG RECTS [MIN_CHECKED], RECTS as x,y,w,h/x,y,w,h/... Exits 1 with a
message naming the plot when a canvas is blank, or when fewer than MIN_CHECKED (default 1) canvases lie inside the screenshot.
Reads the PNG with the standard library alone (zlib; 8-bit RGB or RGBA, not interlaced)."""
import struct
import sys
import zlib


def read_png(path):
    """Returns (width, height, bytes per pixel, rows), each row the unfiltered bytes."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, width = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                sys.exit(f"{path}: only 8-bit RGB or RGBA, not interlaced (depth {depth}, colour type {colour})")
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat.append(body)
    if width is None:
        sys.exit(f"{path}: no IHDR")
    raw = zlib.decompress(b"".join(idat))
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        filt, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        if filt == 1:  # Sub
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif filt == 2:  # Up
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif filt == 3:  # Average
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif filt == 4:  # Paeth
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        elif filt != 0:
            sys.exit(f"{path}: bad filter {filt} on row {y}")
        rows.append(line)
        prev = line
    return width, height, bpp, rows


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    width, height, bpp, rows = read_png(sys.argv[1])
    rects = [tuple(int(v) for v in r.split(",")) for r in sys.argv[2].split("/") if r]
    need = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    checked = 0
    for k, (x, y, w, h) in enumerate(rects):
        if x < 0 or y < 0 or x + w > width or y + h > height or w <= 0 or h <= 0:
            continue  # below the screenshot
        inked = coloured = 0
        for row in rows[y:y + h]:
            for i in range(x * bpp, (x + w) * bpp, bpp):
                r, g, b = row[i], row[i + 1], row[i + 2]
                if r < 235 or g < 235 or b < 235:
                    inked += 1
                    if max(r, g, b) - min(r, g, b) > 60:
                        coloured += 1
        area = w * h
        print(f"plot {k + 1} at {x},{y} {w}x{h}: {inked} pixels drawn ({100.0 * inked / area:.2f} %), "
              f"{coloured} in colour")
        if inked < 0.005 * area or coloured < 20:
            sys.exit(f"plot {k + 1} at {x},{y} {w}x{h} is blank in the screenshot")
        checked += 1
    if checked < need:
        sys.exit(f"only {checked} of the page's {len(rects)} plots lie inside the {width}x{height} screenshot "
                 f"(at least {need} wanted)")
    print(f"{checked} plots drawn in the {width}x{height} screenshot")


if __name__ == "__main__":
    main()
