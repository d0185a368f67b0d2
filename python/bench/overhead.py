#!/usr/bin/env python3
"""Per-call overhead of the binding: Airframe.effectiveness() from Python against the same
library call, ftmr::effectiveness(airframe), timed in a C++ loop inside the same module (same
compiler flags, same process). The difference is what a Python call adds: argument conversion,
pybind11 dispatch and the copy of the 6 x n result into a new numpy array.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/overhead.py [--calls N] [--repeats R]

Prints the best of R repeats of N calls for each, in microseconds per call. Run it on a release
tree (timings under the sanitizers mean nothing).
"""
import argparse
import timeit

import ftmr
from ftmr import _ftmr


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--calls", type=int, default=200000)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--airframe", default=ftmr.preset("x500_gz"))
    args = p.parse_args()
    a = ftmr.Airframe.load(args.airframe)
    native = a._a
    py = min(timeit.repeat(a.effectiveness, number=args.calls, repeat=args.repeats)) / args.calls
    py_native = min(timeit.repeat(lambda: native.effectiveness(None, False), number=args.calls,
                                  repeat=args.repeats)) / args.calls
    prop = min(timeit.repeat(lambda: native.num_rotors, number=args.calls, repeat=args.repeats)) / args.calls
    cpp = min(_ftmr.effectiveness_seconds_per_call(native, args.calls) for _ in range(args.repeats))
    print(f"airframe {a.name} ({a.num_rotors} rotors), best of {args.repeats} x {args.calls} calls")
    print(f"  C++ loop, ftmr::effectiveness(airframe):          {cpp * 1e6:8.3f} us/call")
    print(f"  Python, extension method (no wrapper):            {py_native * 1e6:8.3f} us/call")
    print(f"  Python, ftmr.Airframe.effectiveness():            {py * 1e6:8.3f} us/call")
    print(f"  Python, a property read (dispatch floor):         {prop * 1e6:8.3f} us/call")
    print(f"  overhead per call: {(py_native - cpp) * 1e6:.3f} us (extension), {(py - cpp) * 1e6:.3f} us (package API)")


if __name__ == "__main__":
    main()
