#!/usr/bin/env python3
"""Draws the radial dam break's work-precision diagram (issue 24) from the two tables beside
this file: radial_dam_break.txt (Clawpack, `radial_dam_break.py`) and wbsph_radial.txt
(`wbsph_radial.sh`): the depth error against the radial reference against the seconds of
the time steps (Clawpack's claw.run(), wbsph's loop_seconds), log-log.

    pip install matplotlib; python3 work_precision.py [OUT]   # default benches/work_precision.png
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))


def table(name, skip):
    with open(os.path.join(HERE, name)) as f:
        lines = [l.split() for l in f.read().splitlines()[skip:] if l.strip()]
    return lines


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "../../../benches/work_precision.png")
    fig, ax = plt.subplots(figsize=(7, 5))
    claw = table("radial_dam_break.txt", 2)
    for order, marker in (("1", "s"), ("2", "D")):
        rows = [r for r in claw if r[0] == order]
        ax.loglog([float(r[3]) for r in rows], [float(r[4]) for r in rows], marker=marker,
                  label=f"Clawpack classic, order {order}")
        for r in rows:
            ax.annotate(f"{r[1]}²", (float(r[3]), float(r[4])), fontsize=7)
    ours = table("wbsph_radial.txt", 1)
    for scheme, ratio, marker in (("sph-hu", "1.3", "o"), ("sph-hu", "1", "^"),
                                  ("sph-hu", "0.9", "v"), ("sph", "1.3", "x")):
        rows = [r for r in ours if r[0] == scheme and r[1] == ratio]
        ax.loglog([float(r[4]) for r in rows], [float(r[6]) for r in rows], marker=marker,
                  linestyle="--", label=f"wbsph {scheme}, ℓ = {ratio} Δx")
    ax.set_xlabel("seconds in the time steps (one thread)")
    ax.set_ylabel("depth error Σ ω |h − h_ref| (m³)")
    ax.set_title("radial dam break, t = 0.2 s, 50² … 400²")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
