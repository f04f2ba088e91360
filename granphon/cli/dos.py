"""``granphon dos``: density of states (translational / rotational) and acoustic slowness."""

from __future__ import annotations

import argparse

from .common import (
    FIGURE_SUFFIXES,
    add_crystal_arguments,
    add_output_arguments,
    add_unit_argument,
    check_option_output,
    check_outputs,
    contact_summary,
    crystal_from_args,
)
from .crystal import add_boundary_arguments
from .options import positive

__all__ = ["Command"]


class Command:
    name = "dos"
    help = "density of states on a k-mesh, split into translations and rotations"
    description = (
        "Density of states of a bead packing on a Gamma-centred k-mesh (reduced by the "
        "packing's symmetry), with its translational and rotational parts; optionally the "
        "long-wavelength slowness curves / wave surface of the acoustic branches in a plane. "
        "Default: the paper's FCC crystal of 2 mm glass beads."
    )

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        add_crystal_arguments(parser)
        add_boundary_arguments(parser)
        p = parser.add_argument_group("mesh and output")
        p.add_argument(
            "--mesh",
            type=int,
            nargs="+",
            default=[20],
            help="k-points along each reciprocal vector (one or three integers)",
        )
        p.add_argument(
            "--sigma",
            type=positive("Hz"),
            default=None,
            help="Gaussian width in Hz (default: 1/100 of the highest frequency)",
        )
        p.add_argument(
            "--method",
            default="gaussian",
            choices=["gaussian", "histogram"],
            help="broadening of the sampled modes",
        )
        p.add_argument("--points", type=int, default=1000, help="frequency grid points")
        add_unit_argument(
            p,
            "kHz",
            "frequency axis ('normalized': by the longitudinal cut-off along "
            "the lattice's default path)",
        )
        p.add_argument(
            "--no-symmetry",
            action="store_true",
            help="diagonalise the full mesh instead of the irreducible points",
        )
        add_output_arguments(
            p, "dos.png", "also write the DOS as CSV (omega in rad/s, f in Hz, DOS per Hz)"
        )
        p.add_argument(
            "--slowness",
            default=None,
            help="also plot the acoustic slowness curves and wave surface to this figure file",
        )
        p.add_argument(
            "--plane",
            default="xy",
            choices=["xy", "xz", "yz"],
            help="plane of directions for --slowness",
        )

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        import matplotlib.pyplot as plt
        import numpy as np

        from granphon.dos import density_of_states
        from granphon.errors import GranphonError
        from granphon.plotting import plot_dos, plot_slowness, save_figure
        from granphon.units import frequency_factor

        check_outputs(args, ("csv",))
        if args.slowness:
            check_option_output("--slowness", args.slowness, args.overwrite, FIGURE_SUFFIXES)
        if len(args.mesh) not in (1, 3):
            raise GranphonError(f"--mesh takes one or three integers, got {args.mesh}")
        mesh = args.mesh[0] if len(args.mesh) == 1 else args.mesh  # one: the periodic axes
        crystal = crystal_from_args(args)
        sigma = None if args.sigma is None else args.sigma / frequency_factor("Hz")
        dos = density_of_states(
            crystal,
            mesh=mesh,
            sigma=sigma,
            method=args.method,
            npoints=args.points,
            symmetry=not args.no_symmetry,
        )
        omega_ref = None
        if args.unit == "normalized":
            from granphon.bands import DEFAULT_PATHS

            path = DEFAULT_PATHS.get(str(args.lattice).lower(), "auto")
            omega_ref = crystal.band_structure(path, 100).omega_ref
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        plot_dos(dos, ax, unit=args.unit, omega_ref=omega_ref)
        ax.set_title(
            f"{args.lattice}: {contact_summary(crystal)} ({dos.n_irreducible} irreducible k)",
            fontsize="small",
        )
        save_figure(fig, args.out)
        print(
            f"wrote {args.out}  (integral {dos.integral():.6f} = 6 x {crystal.n_beads} "
            "modes per cell)"
        )
        if args.data:
            table = np.column_stack(
                [
                    dos.omega,
                    dos.frequency,
                    dos.per_hz("total"),
                    dos.per_hz("translational"),
                    dos.per_hz("rotational"),
                ]
            )
            np.savetxt(
                args.data,
                table,
                delimiter=",",
                comments="",
                header="omega_rad_per_s,f_Hz,dos_per_Hz,translational_per_Hz,rotational_per_Hz",
            )
            print(f"wrote {args.data}")
        if args.slowness:
            from granphon.velocity import slowness_surface

            surface = slowness_surface(crystal, plane=args.plane)
            fig, axs = plt.subplots(1, 2, figsize=(10.4, 5.4))
            plot_slowness(surface, axs[0], "slowness")
            plot_slowness(surface, axs[1], "wave")
            save_figure(fig, args.slowness)
            print(f"wrote {args.slowness}")
        return 0
