#!/usr/bin/env python3
"""Benchmark baseline: Pillow writing the same 30 frames as a GIF with its adaptive palette.
Reads raw RGBA frames (argv[1], width argv[2], height argv[3], count argv[4]) and prints JSON:
encode time, file size, and PSNR of the decoded GIF against the frames. Used by
scripts/bench.mjs when Python with Pillow is present; nothing in the app needs it."""
import io, json, math, sys, time
from PIL import Image

path, w, h, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
raw = open(path, 'rb').read()
size = w * h * 4
frames = [Image.frombytes('RGBA', (w, h), raw[i * size:(i + 1) * size]).convert('RGB') for i in range(n)]
# Pillow merges identical consecutive frames into one longer frame; keep the run lengths so
# each decoded frame's error counts as often as its source frames do.
runs = []
for f in frames:
    if runs and runs[-1][0].tobytes() == f.tobytes():
        runs[-1][1] += 1
    else:
        runs.append([f, 1])
t = time.perf_counter()
pal = [f.convert('P', palette=Image.ADAPTIVE, colors=256) for f in frames]
buf = io.BytesIO()
pal[0].save(buf, format='GIF', save_all=True, append_images=pal[1:], duration=40, loop=0)
ms = (time.perf_counter() - t) * 1000
buf.seek(0)
gif = Image.open(buf)
se, count = 0.0, 0
for i, (f, k) in enumerate(runs):
    gif.seek(i)
    a = gif.convert('RGB').tobytes()
    b = f.tobytes()
    se += k * sum((x - y) ** 2 for x, y in zip(a, b))
    count += k * len(a)
mse = se / count
print(json.dumps({'ms': ms, 'bytes': len(buf.getvalue()), 'psnr': 10 * math.log10(255 * 255 / mse) if mse else 99}))
