"""``granphon transmission``: steady-state transmission through N layers of a packing."""

from __future__ import annotations

import argparse

from .common import (
    add_crystal_arguments,
    add_output_arguments,
    add_stacking_direction_argument,
    add_unit_argument,
    check_outputs,
    contact_summary,
    crystal_from_args,
)
from .damping import add_damping_arguments
from .options import nonnegative, positive

__all__ = ["Command"]

_EXCITATIONS = {
    "L": "translation along the direction",
    "T": "transverse translation",
    "R": "rotation about the direction",
}


class Command:
    name = "transmission"
    help = "transmission spectrum of a finite stack of layers, driven at one face"
    description = (
        "Drive a stack of N layers of the packing at one face and receive at the other "
        "(steady state, granphon.transmission): a rigid plate moving along the excitation "
        "with a matched absorbing end (rigid-absorbing, default), a free end (rigid-free), "
        "or a wave incident from a semi-infinite copy of the crystal (semi-infinite). Plots "
        "the transmission T on a log scale against frequency, one line per --layers value "
        "and one panel per --excitation. Default: the paper's FCC of 2 mm glass beads "
        "along x; frequencies from --fmin to --fmax in Hz (default up to 1.25 times the "
        "highest band frequency along the direction)."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        from granphon.transmission import LEADS

        add_crystal_arguments(parser)
        add_damping_arguments(parser)  # dashpots of the sample (the leads stay lossless)
        s = parser.add_argument_group("sample")
        s.add_argument("--layers", type=int, nargs="+", default=[20], help="number(s) of layers N")
        s.add_argument(
            "--excitation",
            nargs="+",
            default=["L", "T", "R"],
            choices=list(_EXCITATIONS),
            help="drive(s): " + ", ".join(f"{k} {v}" for k, v in _EXCITATIONS.items()),
        )
        s.add_argument(
            "--leads",
            default="rigid-absorbing",
            choices=list(LEADS),
            help="boundary conditions of the two faces (see the description)",
        )
        add_stacking_direction_argument(
            s, "stacking direction (Cartesian), normal to lattice planes"
        )
        s.add_argument(
            "--fmin",
            type=nonnegative("Hz"),
            default=0.0,
            help="lowest frequency (Hz); 0 starts just above zero",
        )
        s.add_argument("--fmax", type=positive("Hz"), default=None, help="highest frequency (Hz)")
        s.add_argument("--points", type=int, default=1500, help="number of frequencies")
        o = parser.add_argument_group("output")
        add_unit_argument(o, "kHz")
        add_output_arguments(
            o,
            "transmission.png",
            "also write the spectra as .npz (omega in rad/s, T per excitation and N)",
        )

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import matplotlib.pyplot as plt
        import numpy as np

        from granphon.analytic import DiscreteFCC
        from granphon.errors import GranphonError, check_int
        from granphon.layers import layer_blocks
        from granphon.plotting import save_figure
        from granphon.plotting.transmission import plot_transmission
        from granphon.transmission import transmission

        check_outputs(args, ("npz",))
        layers = [check_int("--layers", n, 1) for n in args.layers]
        points = check_int("--points", args.points, 2)
        crystal = crystal_from_args(args)
        lb = layer_blocks(crystal, args.direction)  # checks the direction
        k = np.linspace(0, np.pi / lb.spacing, 64)[:, None] * lb.direction
        top = crystal.omega(k).max()  # the highest band along the direction
        d = lb.direction
        w_max = 2 * np.pi * args.fmax if args.fmax else 1.25 * top
        w_min = max(2 * np.pi * args.fmin, 1e-3 * w_max)
        if w_min >= w_max:
            raise GranphonError(f"--fmin ({args.fmin} Hz) must be below --fmax ({args.fmax} Hz)")
        omega = np.linspace(w_min, w_max, points)
        try:
            omega_ref = DiscreteFCC.from_crystal(crystal).cutoffs()["L"]
        except GranphonError:
            omega_ref = None
        unit = args.unit if args.unit != "normalized" or omega_ref else "kHz"
        fig, axes = plt.subplots(
            len(args.excitation),
            1,
            figsize=(7, 3.2 * len(args.excitation)),
            sharex=True,
            squeeze=False,
        )
        data = {"omega": omega}
        for ax, exc in zip(axes[:, 0], args.excitation, strict=True):
            res = [transmission(crystal, d, n, omega, exc, args.leads) for n in layers]
            for r in res:
                data[f"T_{exc}_{r.n_layers}"] = r.transmission
            plot_transmission(
                res,
                ax,
                unit=unit,
                omega_ref=omega_ref,
                title=f"{exc} drive ({_EXCITATIONS[exc]}), {args.leads}",
                legend=ax is axes[0, 0],
            )
            if ax is not axes[-1, 0]:
                ax.set_xlabel("")
        title = f"{args.lattice}: " + contact_summary(crystal, ("g_b", "g_t"))
        if crystal.damped:
            c = crystal.contacts
            title += (
                rf", dashpots $\eta_n$ = {c.eta_n.max():.3g} N s/m, "
                rf"$\eta_s$ = {c.eta_s.max():.3g} N s/m"
            )
        fig.suptitle(title, fontsize="small")
        fig.tight_layout()
        save_figure(fig, args.out)
        if args.data:
            np.savez(args.data, **data)
        print(
            f"transmission through {', '.join(map(str, layers))} layers, "
            f"{len(args.excitation)} excitation(s), {points} frequencies up to "
            f"{w_max / (2e3 * np.pi):.4g} kHz ({args.leads}); wrote {args.out}"
            + (f" and {args.data}" if args.data else "")
        )
        return 0
