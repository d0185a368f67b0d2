#!/usr/bin/env python3
"""Recovery envelope of my quadrotor after the loss of one rotor, as heat maps.

    PYTHONPATH=build/python /usr/bin/python3 examples/envelope_heatmap.py [--airframe F] [--failed-rotor K]
        [--range DEG] [--step DEG] [--controller all|PD|SMC|BSC] [--out envelope.png]

For each initial roll phi0 and pitch theta0 on the grid [-range, range] (deg) and each
controller: 2 = certified by the planner (eq. (29)) and recovered in simulation, 1 = recovered
only, 0 = neither (-1: certified but not recovered). Writes one PNG with a panel per controller
and prints the recovered share per controller.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ftmr  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--airframe", default=ftmr.preset("quadrotor_paper"))
    p.add_argument("--failed-rotor", type=int, default=4)
    p.add_argument("--range", type=float, default=40.0)
    p.add_argument("--step", type=float, default=5.0)
    p.add_argument("--controller", default="all")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--out", default="envelope.png")
    args = p.parse_args()
    laws = ["PD", "SMC", "BSC"] if args.controller == "all" else [args.controller]
    r = ftmr.verify_envelope(ftmr.Airframe.load(args.airframe), args.failed_rotor,
                             phi0_range_deg=(-args.range, args.range), theta0_range_deg=(-args.range, args.range),
                             step_deg=args.step, controller=args.controller, threads=args.threads)
    phi, theta = r.phi0_deg, r.theta0_deg
    fig, axes = plt.subplots(1, len(laws), figsize=(4.2 * len(laws), 4), squeeze=False)
    for ax, law in zip(axes[0], laws):
        rec, cert = r.grid("simulated_recovered", law), r.grid("certified", law)
        cls = np.where(cert == 1, np.where(rec == 1, 2, -1), np.where(rec == 1, 1, 0))
        im = ax.imshow(cls, origin="lower", cmap="RdYlGn", vmin=-1, vmax=2, aspect="auto",
                       extent=[theta[0], theta[-1], phi[0], phi[-1]])
        ax.set_title(f"{law}: rotor {args.failed_rotor} lost")
        ax.set_xlabel("theta0 [deg]")
        ax.set_ylabel("phi0 [deg]")
        print(f"{law}: recovered {np.nanmean(rec):.4f} of {rec.size} cells, certified {np.nanmean(cert):.4f}")
    fig.colorbar(im, ax=axes[0].tolist(), ticks=[-1, 0, 1, 2], label="-1 cert. only, 0 none, 1 sim. only, 2 both")
    fig.savefig(args.out, dpi=100)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
