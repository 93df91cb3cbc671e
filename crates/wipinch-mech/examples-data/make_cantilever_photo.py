"""Writes cantilever-photo.png: a synthetic side photo of the cantilever test (docs/measure.md).

The heavy elastica of an overhang of two bending lengths (l/c = 2, the ASTM D1388 angle 41.49
degrees), shot here by RK4 on its edge curvature, drawn 5 px thick (anti-aliased), dark (35) on
a light background (225), 360 x 300 px: c = 100 px, so at 80 px/cm c = 1.25 cm and a fabric of
rho = 0.02 g/cm2 has K' = rho * c^3 = 3.906e-2 gf cm2/cm. The strip leaves the platform edge at
(60, 50) px and lies level to the left of it. Standard library only.
"""
import math
import struct
import zlib

LAMBDA, C_PX, EDGE, W, H = 2.0, 100.0, (60.0, 50.0), 360, 300


def shoot(k0, n=2000):
    h = LAMBDA / n
    y = [0.0, k0, 0.0, 0.0]
    pts = [(0.0, 0.0)]

    def f(s, y):
        return [y[1], -(LAMBDA - s) * math.cos(y[0]), math.cos(y[0]), math.sin(y[0])]

    for i in range(n):
        s = i * h
        k1 = f(s, y)
        k2 = f(s + h / 2, [a + h / 2 * b for a, b in zip(y, k1)])
        k3 = f(s + h / 2, [a + h / 2 * b for a, b in zip(y, k2)])
        k4 = f(s + h, [a + h * b for a, b in zip(y, k3)])
        y = [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4)]
        pts.append((y[2], y[3]))
    return y[1], pts


lo, hi = 0.0, LAMBDA * LAMBDA / 2
for _ in range(60):
    mid = (lo + hi) / 2
    if shoot(mid)[0] > 0:
        hi = mid
    else:
        lo = mid
_, shape = shoot((lo + hi) / 2)
path = [(0.0, EDGE[1])] + [(EDGE[0] + C_PX * x, EDGE[1] + C_PX * y) for x, y in shape[::10]]
img = [[225] * W for _ in range(H)]
for (ax, ay), (bx, by) in zip(path, path[1:]):
    dx, dy = bx - ax, by - ay
    l2 = dx * dx + dy * dy
    if l2 == 0:
        continue
    for yy in range(max(0, int(min(ay, by) - 4)), min(H, int(max(ay, by) + 4) + 1)):
        for xx in range(max(0, int(min(ax, bx) - 4)), min(W, int(max(ax, bx) + 4) + 1)):
            t = max(0.0, min(1.0, ((xx - ax) * dx + (yy - ay) * dy) / l2))
            d = math.hypot(xx - ax - t * dx, yy - ay - t * dy)
            v = round(225 - 190 * max(0.0, min(1.0, 3.0 - d)))
            img[yy][xx] = min(img[yy][xx], v)
raw = b"".join(b"\x00" + bytes(row) for row in img)


def chunk(tag, data):
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))


png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
with open("cantilever-photo.png", "wb") as f:
    f.write(png)
