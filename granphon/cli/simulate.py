"""``granphon simulate``: wave propagation in a periodic packing, shown as a 2D-FFT map."""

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
from .crystal import hertz_law
from .options import positive

__all__ = ["Command"]


class Command:
    name = "simulate"
    help = "time-domain wave propagation on a layered supercell, 2D-FFT dispersion map"
    description = (
        "Excite the second layer of a periodic layered supercell (the paper's Sec. 'Numerical "
        "wave propagation': 200 square layers of 4x4 beads, velocity kick L, T or R), "
        "integrate the 6-DOF equations of motion with velocity Verlet, and plot the 2D FFT "
        "of the layer-averaged signals in log scale with the discrete model's branches "
        "drawn over it. Default: the paper's FCC of 2 mm glass beads along x. Rolling and "
        "twisting resistance as in the paper's figSimCoh: --g-b-rel 0.1 --g-t-rel 0.1."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        from granphon.simulate import EXCITATIONS

        add_crystal_arguments(parser)
        s = parser.add_argument_group("simulation")
        s.add_argument(
            "--excitation",
            default="L",
            choices=list(EXCITATIONS),
            help="kick of the second layer: "
            + ", ".join(f"{e.name} {e.meaning}" for e in EXCITATIONS.values())
            + " (rotations also get a rotation angle)",
        )
        s.add_argument("--layers", type=int, default=200, help="number of layers")
        s.add_argument(
            "--cross-section",
            type=int,
            nargs=2,
            default=(4, 4),
            metavar=("C1", "C2"),
            help="repetitions of the two in-plane lattice vectors",
        )
        s.add_argument("--samples", type=int, default=2048, help="number of time samples")
        s.add_argument(
            "--sample-dt", type=positive("s"), default=1e-6, help="sampling interval (s)"
        )
        s.add_argument(
            "--dt",
            type=positive("s"),
            default=None,
            help="integration step (s); default: chosen from the highest frequency",
        )
        add_stacking_direction_argument(
            s, "propagation direction (Cartesian), normal to lattice planes"
        )
        s.add_argument(
            "--amplitude",
            type=positive("m/s"),
            default=1e-5,
            help="kick velocity (m/s); matters only with --nonlinear",
        )
        s.add_argument(
            "--nonlinear",
            action="store_true",
            help="Hertz normal force around the static overlap (from --young, "
            "--poisson, --normal-force) instead of the linear spring",
        )
        o = parser.add_argument_group("output")
        o.add_argument(
            "--component",
            default=None,
            help="signal to transform: 'kinetic' (default, every branch weighted "
            "by its kinetic energy) or e.g. v_l, v_t1, w_l, r_l, v_x, w_z",
        )
        add_unit_argument(o, "kHz")
        o.add_argument(
            "--k-unit",
            default="rad/m",
            choices=["rad/m", "normalized"],
            help="wave-number axis: rad/m or k d / pi (d the layer spacing)",
        )
        o.add_argument(
            "--dynamic-range",
            type=positive("decades"),
            default=4.0,
            help="decades of FFT magnitude shown",
        )
        add_output_arguments(
            o, "map.png", "also write the map as .npz (k in rad/m, omega in rad/s, magnitude)"
        )
        o.add_argument("--no-progress", action="store_true", help="hide the progress bar")

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import matplotlib.pyplot as plt
        import numpy as np

        from granphon.plotting import plot_simulation, save_figure
        from granphon.simulate import wave_propagation

        check_outputs(args, ("npz",))
        crystal = crystal_from_args(args)
        nonlinear = hertz_law(crystal) if args.nonlinear else False
        res = wave_propagation(
            crystal,
            args.excitation,
            args.layers,
            tuple(args.cross_section),
            args.samples,
            args.sample_dt,
            direction=args.direction,
            amplitude=args.amplitude,
            dt=args.dt,
            nonlinear=nonlinear,
            progress=False if args.no_progress else None,
        )
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        title = (
            f"{args.lattice}, {args.excitation} kick: {res.supercell.n_beads} beads, "
            + contact_summary(crystal, ("g_b", "g_t"))
            + (", Hertz" if res.nonlinear else "")
        )
        plot_simulation(
            res,
            args.component,
            ax,
            unit=args.unit,
            k_unit=args.k_unit,
            dynamic_range=args.dynamic_range,
            title=title,
        )
        save_figure(fig, args.out)
        if args.data:
            k, omega, mag = res.dispersion(args.component)
            np.savez(args.data, k=k, omega=omega, magnitude=mag)
        print(
            f"{res.supercell.n_beads} beads, {res.n_samples} samples, dt = {res.dt:.4g} s "
            f"({res.substeps} steps/sample), integration {res.elapsed:.2f} s "
            f"({res.bead_steps_per_second:.3g} bead-steps/s), relative energy drift "
            + (
                f"(total energy) {res.energy.drift('total'):.2e}"
                if res.nonlinear
                else f"(leapfrog invariant) {res.energy.drift('shadow'):.2e}"
            )
            + f"; "
            f"wrote {args.out}" + (f" and {args.data}" if args.data else "")
        )
        return 0
