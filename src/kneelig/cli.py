"""The ``kneelig`` command line: ``kneelig simulate`` runs the paper's landing."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from . import plot
from .errors import KneeligError
from .model import LandingModel
from .paper import paper_initial_state
from .parameters import Parameters
from .result import SimulationResult
from .simulation import DEFAULT_ATOL, DEFAULT_METHOD, DEFAULT_RTOL, METHODS, simulate


def run_paper_landing(
    output: Path,
    *,
    method: str = DEFAULT_METHOD,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    t_end: float = 1.0,
) -> tuple[SimulationResult, list[Path]]:
    """Simulate Table I with Table II and write the paper's figures into ``output``."""
    model = LandingModel(Parameters.paper())
    q0, qd0 = paper_initial_state()
    result = simulate(model, q0, qd0, t_end=t_end, method=method, rtol=rtol, atol=atol)
    figures = [
        plot.save(plot.coordinates(result), output / "fig2_coordinates.png"),
        plot.save(
            plot.stick_figures(result, (0.0, t_end / 2, t_end)), output / "fig3_stick_figures.png"
        ),
        plot.save(plot.ligament(result), output / "ligament.png"),
        plot.save(plot.energies(result), output / "energies.png"),
    ]
    return result, figures


def _simulate(args: argparse.Namespace) -> int:
    result, figures = run_paper_landing(
        Path(args.output), method=args.method, rtol=args.rtol, atol=args.atol, t_end=args.t_end
    )
    print("kneelig: the paper's landing (Table I parameters, Table II initial state)")
    print(result.summary())
    for path in figures:
        print(f"wrote {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``kneelig`` command."""
    parser = argparse.ArgumentParser(prog="kneelig", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    sim = commands.add_parser("simulate", help="simulate the paper's landing, write figures")
    sim.add_argument("--output", default="figures", help="folder for the PNGs (default: figures)")
    sim.add_argument("--method", default=DEFAULT_METHOD, choices=METHODS)
    sim.add_argument("--rtol", type=float, default=DEFAULT_RTOL)
    sim.add_argument("--atol", type=float, default=DEFAULT_ATOL)
    sim.add_argument("--t-end", type=float, default=1.0, help="duration [s] (default 1)")
    sim.set_defaults(handler=_simulate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``kneelig`` console script."""
    import matplotlib

    matplotlib.use("Agg")
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args))
    except KneeligError as error:
        print(f"kneelig: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
