#!/usr/bin/env python3
"""Derived test photos for the reliability tests (tests/e2e/robustness.spec.ts), made from
tests/fixtures/astronaut.png so that expected results follow from the transform.
Needs Pillow; the outputs are small and committed (tests/fixtures/derived/), so the test
run itself needs nothing but Node. Run: python3 scripts/make-fixtures.py"""
import struct, zlib
from pathlib import Path
from PIL import Image

root = Path(__file__).resolve().parent.parent
out = root / 'tests' / 'fixtures' / 'derived'
out.mkdir(parents=True, exist_ok=True)
astro = Image.open(root / 'tests' / 'fixtures' / 'astronaut.png').convert('RGB')
face = astro.crop((160, 60, 288, 188))  # 128×128 around the face

# Animated GIF and WebP: the face, then the face flipped. The app must use frame 1 and say so.
frames = [face, face.transpose(Image.FLIP_LEFT_RIGHT)]
frames[0].save(out / 'animated.gif', save_all=True, append_images=frames[1:], duration=200, loop=0)
frames[0].save(out / 'animated.webp', save_all=True, append_images=frames[1:], duration=200, loop=0, lossless=True)

# Transparent PNG: the face, with columns 0–31 fully transparent and 32–63 half transparent.
rgba = face.convert('RGBA')
px = rgba.load()
for y in range(128):
    for x in range(64):
        r, g, b, _ = px[x, y]
        px[x, y] = (r, g, b, 0 if x < 32 else 128)
rgba.save(out / 'transparent.png')

# CMYK JPEG (Adobe): left half pure cyan, right half pure magenta.
cmyk = Image.new('CMYK', (64, 64))
cp = cmyk.load()
for y in range(64):
    for x in range(64):
        cp[x, y] = (255, 0, 0, 0) if x < 32 else (0, 255, 0, 0)
cmyk.save(out / 'cmyk.jpg', quality=95)

def png_chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)

def write_png(path, w, h, bit_depth, color_type, rows, extra=b''):
    raw = b''.join(b'\x00' + r for r in rows)
    ihdr = struct.pack('>IIBBBBB', w, h, bit_depth, color_type, 0, 0, 0)
    path.write_bytes(b'\x89PNG\r\n\x1a\n' + png_chunk(b'IHDR', ihdr) + extra + png_chunk(b'IDAT', zlib.compress(raw, 9)) + png_chunk(b'IEND', b''))

# 16-bit RGB PNG: each channel 0xC040 (= 192.25 of 255) left, 0x4010 right.
row = b''.join(struct.pack('>HHH', 0xC040, 0x4010, 0x2000) for _ in range(32)) + b''.join(struct.pack('>HHH', 0x4010, 0xC040, 0xFFFF) for _ in range(32))
write_png(out / 'rgb16.png', 64, 64, 16, 2, [row] * 64)

# A PNG with an embedded ICC profile: sRGB primaries but a linear (gamma 1.0) tone curve.
# Grey 128 in that space is linear 0.502, which is about 188 in sRGB: shown in sRGB, the
# photo must look lighter than its raw bytes.
def s15(v):
    return struct.pack('>i', round(v * 65536))

def xyz(x, y, z):
    return b'XYZ ' + b'\0' * 4 + s15(x) + s15(y) + s15(z)

def desc(text):
    t = text.encode('ascii') + b'\0'
    return b'desc' + b'\0' * 4 + struct.pack('>I', len(t)) + t + b'\0' * 4 + b'\0' * 4 + b'\0' * 2 + b'\0' + b'\0' * 67

curv = b'curv' + b'\0' * 4 + struct.pack('>I', 1) + struct.pack('>H', 0x0100) + b'\0\0'
tags = [
    (b'desc', desc('facewarp test: linear sRGB')),
    (b'wtpt', xyz(0.9642, 1.0, 0.8249)),
    (b'rXYZ', xyz(0.4361, 0.2225, 0.0139)),
    (b'gXYZ', xyz(0.3851, 0.7169, 0.0971)),
    (b'bXYZ', xyz(0.1431, 0.0606, 0.7141)),
    (b'rTRC', curv), (b'gTRC', curv), (b'bTRC', curv),
    (b'cprt', b'text' + b'\0' * 4 + b'public domain\0'),
]
offset = 128 + 4 + 12 * len(tags)
table, body = b'', b''
for sig, data in tags:
    while (offset + len(body)) % 4:
        body += b'\0'
    table += sig + struct.pack('>II', offset + len(body), len(data))
    body += data
size = offset + len(body)
header = struct.pack('>I', size) + b'none' + struct.pack('>I', 0x02100000) + b'mntr' + b'RGB ' + b'XYZ ' + b'\0' * 12 + b'acsp' + b'\0' * 4 + b'\0' * 4 + b'\0' * 4 + b'\0' * 4 + b'\0' * 8 + b'\0' * 4 + s15(0.9642) + s15(1.0) + s15(0.8249) + b'\0' * 4 + b'\0' * 16 + b'\0' * 28
assert len(header) == 128, len(header)
profile = header + struct.pack('>I', len(tags)) + table + body
iccp = png_chunk(b'iCCP', b'linear\0\0' + zlib.compress(profile))
grey = bytes([128, 128, 128]) * 64
write_png(out / 'icc-linear.png', 64, 64, 8, 2, [grey] * 64, extra=iccp)
# The same bytes without a profile, for comparison.
write_png(out / 'no-icc.png', 64, 64, 8, 2, [grey] * 64)
for f in sorted(out.iterdir()):
    print(f.relative_to(root), f.stat().st_size)
