"""The wrinkle of the paper's handkerchief trial, drawn from the run's frames: the strip at the
end of the press, mid-wipe, at the end of the wipe and after it settled on its own, with the
pads. Writes docs/python-wrinkle.png (the figure in docs/python.md):

    python python/examples/wrinkle.py docs/python-wrinkle.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import wipinch  # noqa: E402

run = wipinch.simulate(model="hysteretic", segment_length="1mm")
f = run.frames
print(run.outcome)

fig, ax = plt.subplots(figsize=(8, 2.8), dpi=110)
phase = np.array(f.phase)
picks = [
    ("end of the press", np.flatnonzero(phase == "press")[-1]),
    ("mid-wipe", np.flatnonzero(phase == "wipe")[len(np.flatnonzero(phase == "wipe")) // 2]),
    ("end of the wipe", np.flatnonzero(phase == "wipe")[-1]),
    ("settled, hand gone", len(f) - 1),
]
pad_mm = run.scenario["fingers"]["pad_length_mm"]
for (label, t), colour in zip(picks, ["0.75", "0.5", "tab:blue", "tab:red"]):
    x_mm, z_mm = 1e3 * f.nodes_m[t, :, 0], 1e3 * f.nodes_m[t, :, 1]
    ax.plot(x_mm, z_mm, color=colour, lw=2, label=f"{label} (t = {f.t_s[t]:.1f} s)")
    for p in range(f.pad_center_m.shape[1]):
        if f.pad_in_contact[t, p]:
            cx, cz = 1e3 * f.pad_center_m[t, p]
            ax.add_patch(plt.Rectangle((cx - pad_mm / 2, cz), pad_mm, 4, color=colour, alpha=0.4))
ax.axhline(0, color="k", lw=0.8)
ax.set_xlabel("x [mm]")
ax.set_ylabel("z [mm]")
ax.set_xlim(-60, 60)
ax.set_aspect("equal")
ax.legend(loc="upper left", fontsize=8, frameon=False)
o = run.outcome
ax.set_title(
    f"{run.scenario['fabric']['name']}, {run.model} model: peak {o.peak_height_after_mm:.1f} mm "
    f"after settling, stands: {o.stands}",
    fontsize=10,
)
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "wrinkle.png", bbox_inches="tight")
