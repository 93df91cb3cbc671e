"""Writes wipe.csv and wipe.json: the same synthetic recording in both input formats.

Side view (x along the wipe, y up), millimetres, 100 Hz. Ground truth by construction:
  0.0-0.5 s  static              (both fingers press the cloth)
  0.5-2.0 s  wiping-deformation  (finger 0 drags the cloth 30 mm toward finger 1 at 20 mm/s)
  2.0-2.5 s  static              (hold)
Markers: fingertip 5 mm above the cloth marker under it; one extra cloth marker 20 mm beyond
finger 1 (it stays). Gaussian marker noise sigma = 0.1 mm on every coordinate, seed 4.
"""
import json
import random

rng = random.Random(4)
RATE, SIGMA = 100, 0.1
n = int(2.5 * RATE) + 1
t = [round(k / RATE, 2) for k in range(n)]


def x0(time):
    return 20.0 * min(max(time - 0.5, 0.0), 1.5)


def noisy(points):
    return [[round(c + rng.gauss(0.0, SIGMA), 3) for c in p] for p in points]


tracks = {
    "tip0": noisy([[x0(s), 5.0] for s in t]),
    "obj0": noisy([[x0(s), 0.0] for s in t]),
    "tip1": noisy([[60.0, 5.0] for s in t]),
    "obj1": noisy([[60.0, 0.0] for s in t]),
    "pt0": noisy([[80.0, 0.0] for s in t]),
}

with open("wipe.csv", "w") as f:
    f.write("# wipinch classify example: press, wipe (finger 0 drags the cloth 30 mm), hold\n")
    cols = ["tip0", "obj0", "tip1", "obj1", "pt0"]
    f.write("t_s," + ",".join(f"{c}_{a}_mm" for c in cols for a in "xy") + "\n")
    for k in range(n):
        f.write(f"{t[k]}," + ",".join(f"{v}" for c in cols for v in tracks[c][k]) + "\n")

doc = {
    "format": "wipinch-tracks",
    "version": 1,
    "length_unit": "mm",
    "t_s": t,
    "fingers": [
        {"name": "0", "tip": tracks["tip0"], "object": tracks["obj0"]},
        {"name": "1", "tip": tracks["tip1"], "object": tracks["obj1"]},
    ],
    "object_points": [{"name": "pt0", "track": tracks["pt0"]}],
}
with open("wipe.json", "w") as f:
    json.dump(doc, f, separators=(",", ":"))
    f.write("\n")
