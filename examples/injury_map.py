"""Which landings are risky: peak ligament strain over knee flexion × trunk angle at landing.

The paper's model (default): sweeps the landing posture (knee flexion θ1 + θ2 and trunk angle
θ3, shank kept at 30°) at several drop heights with the impact map's initial velocities and
bone contact, and draws the equivalent ligament's peak strain, one heat map per height.

The human model (``--model human``): the same posture keys about its touchdown posture (shank
vertical, foot 35° toes down), drawn in peak ACL strain (the more strained bundle, one knee,
touchdown to the lowest COM).

    python examples/injury_map.py --output examples/figures [--heights 0.3,0.5,0.8]
    python examples/injury_map.py --model human --output examples/figures
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np

import kneelig
from kneelig.show import plot
from kneelig.studies.sweep import sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default="figures", type=Path)
    parser.add_argument("--model", choices=("paper", "human"), default="paper")
    parser.add_argument("--heights", default=None, help="drop heights [m], comma-separated")
    parser.add_argument("--knee", default=None, help="knee flexion at landing [deg]")
    parser.add_argument("--trunk", default=None, help="trunk angle at landing [deg]")
    args = parser.parse_args()
    human = args.model == "human"
    defaults = DEFAULTS[args.model]
    heights = [float(h) for h in (args.heights or defaults["heights"]).split(",")]
    grid = {
        "drop_height": heights,
        "knee_flexion": _radians(args.knee or defaults["knee"]),
        "trunk_angle": _radians(args.trunk or defaults["trunk"]),
    }
    if human:
        base, value, what = kneelig.HumanParameters.physiological(), "peak_acl_strain", "ACL"
    else:
        base, value = kneelig.Parameters.paper(bone_contact=True), "peak_ligament_strain"
        what = "ligament"
    frame = sweep(base, grid)
    failed = int((frame["error"] != "").sum())
    print(f"{len(frame)} landings, {failed} failed, {int(frame.recovered.sum())} recovered")
    for height in heights:
        rows = frame[frame.drop_height == height]
        worst = rows.loc[rows[value].idxmax()]
        print(
            f"H = {height:g} m: peak {what} strain {100 * rows[value].min():.1f} .. "
            f"{100 * rows[value].max():.1f} %, highest at knee flexion "
            f"{np.rad2deg(worst.knee_flexion):.0f}°, trunk {np.rad2deg(worst.trunk_angle):.0f}°"
        )
        model = "human model" if human else "paper's model"
        title = f"Peak {what} strain [%], {model}, drop height {height:g} m"
        fig = plot.risk_map(rows, value=value, title=title, mark_implausible=human)
        name = f"{'human_' if human else ''}injury_map_h{round(100 * height):03d}.png"
        print("wrote", plot.save(fig, args.output / name))


DEFAULTS = {
    "paper": {"heights": "0.3,0.5,0.8", "knee": "40,55,70,85,100,115", "trunk": "0,10,20,30,40,50"},
    "human": {"heights": "0.3,0.45,0.6", "knee": "5,10,15,20,25,30,35", "trunk": "10,20,30,40"},
}
"""Each model's default grid (heights [m], angles [deg])."""


def _radians(degrees: str) -> list[float]:
    return list(np.deg2rad([float(a) for a in degrees.split(",")]))


if __name__ == "__main__":
    main()
