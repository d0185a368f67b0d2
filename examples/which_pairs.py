#!/usr/bin/env python3
"""Which rotors - alone or in pairs - can my multirotor lose and still hover?

    PYTHONPATH=build/python /usr/bin/python3 examples/which_pairs.py [AIRFRAME.toml] [--max-failures K]

Default: the hexacopter of Giribet et al. (data/airframes/hexacopter_paper.toml), every single
failure and every pair. Prints one line per failure set (rotors 1-based): the verdict
(controllable / still / spinning / none) and the saturation margin of that verdict's hover in N
of rotor thrust, then the sets it cannot lose.
"""
import argparse

import ftmr


def verdict_margin(case):
    """N: the margin of the verdict's hover (still for controllable / still, else spinning)."""
    if case.verdict in ("controllable", "still"):
        return case.still_hover.margin_N
    if case.verdict == "spinning":
        return case.spinning_hover.margin_N
    return None


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("airframe", nargs="?", default=ftmr.preset("hexacopter_paper"))
    p.add_argument("--max-failures", type=int, default=2)
    args = p.parse_args()
    airframe = ftmr.Airframe.load(args.airframe)
    result = ftmr.hover_after_failure(airframe, max_failures=args.max_failures,
                                      progress=lambda done, total: print(f"  {done}/{total} failure sets", end="\r"))
    print(f"{airframe.name}: {airframe.num_rotors} rotors, m g = {airframe.weight:.4f} N")
    print(f"{'failed':<10} {'verdict':<13} margin N")
    lost = []
    for case in result.cases:
        rotors = ",".join(str(int(k)) for k in case.failed)
        m = verdict_margin(case)
        print(f"{rotors:<10} {case.verdict:<13} {'-' if m is None else f'{m:.4f}'}")
        if case.verdict == "none":
            lost.append(rotors)
    print("cannot lose:", " ".join(lost) if lost else "none of these sets")


if __name__ == "__main__":
    main()
