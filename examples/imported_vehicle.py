#!/usr/bin/env python3
"""Bring your own vehicle: import the x500 twice (PX4 parameters and its Gazebo model), compare
the two effectiveness matrices and what each says about losing one rotor.

    PYTHONPATH=build/python /usr/bin/python3 examples/imported_vehicle.py [--failed K]

PX4's parameters carry no mass, inertia or thrust; the overlay data/vehicles/x500/px4_overlay.toml
gives the Gazebo model's. Rotor k (1-based) = PX4 CA_ROTOR{k-1} = Gazebo motorNumber k-1.
"""
import argparse
import os

import numpy as np

import ftmr


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--failed", type=int, default=None, help="one 1-based rotor (default: each in turn)")
    args = p.parse_args()
    x500 = os.path.join(ftmr.DATA_DIR, "vehicles", "x500")
    px4 = ftmr.import_px4(os.path.join(x500, "4001_gz_x500"), os.path.join(x500, "px4_overlay.toml"), name="x500_px4")
    gz = ftmr.import_sdf(os.path.join(x500, "models", "x500", "model.sdf"), model_path=[os.path.join(x500, "models")],
                         name="x500_gz")
    d = px4.effectiveness() - gz.effectiveness()
    print("effectiveness PX4 - Gazebo, rows tau_x tau_y tau_z [N m/N] f_x f_y f_z [N/N], rotors 1..4:")
    print(np.array2string(d, precision=4, suppress_small=True))
    for a in (px4, gz):
        r = ftmr.hover_after_failure(a, failed=args.failed)
        for c in r.cases:
            sp = c.spinning_hover
            rate = "-" if sp.yaw_rate_rad_s is None else f"{sp.yaw_rate_rad_s:.3f} rad/s"
            margin = "-" if sp.margin_N is None else f"{sp.margin_N:.4f} N"
            print(f"{a.name}: rotor {','.join(str(int(k)) for k in c.failed)} lost: {c.verdict}, "
                  f"spinning margin {margin}, yaw rate {rate}")


if __name__ == "__main__":
    main()
