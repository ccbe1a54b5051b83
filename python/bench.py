#!/usr/bin/env python3
"""Per-call and per-state cost of the reduced model's forward acceleration from Python: one
call per state (coop.forward_acceleration, and its matrix-free variant) against the batch path
(coop.forward_acceleration_batch over an (n, 13) array). Prints the best of `--repeat` timings
per state, in process CPU time by default (robust on a loaded host; --clock wall for
wall-clock time).

    PYTHONPATH=build/python /usr/bin/python3 python/bench.py [--scenario fixtures/paper_peeling.yaml]
"""
import argparse
import pathlib
import platform
import time

import numpy as np

import coop


CLOCKS = {"process": time.process_time, "wall": time.perf_counter}
clock = CLOCKS["process"]


def best_per_item(function, items, repeat):
    """The fastest of `repeat` runs of function(), divided by `items` [s]."""
    best = float("inf")
    for _ in range(repeat):
        start = clock()
        function()
        best = min(best, clock() - start)
    return best / items


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(root / "fixtures" / "paper_peeling.yaml"))
    parser.add_argument("--state", default=str(root / "fixtures" / "states" / "paper_moving.yaml"))
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--clock", choices=sorted(CLOCKS), default="process")
    args = parser.parse_args()
    global clock
    clock = CLOCKS[args.clock]

    model = coop.load_scenario(args.scenario).model
    state, inp = coop.load_state(args.state, model)
    data = coop.Data(model)
    rng = np.random.default_rng(1)
    print(f"coop Python bindings, {platform.python_implementation()} {platform.python_version()}, "
          f"numpy {np.__version__}; scenario {pathlib.Path(args.scenario).name} "
          f"(N = {model.num_arms}); best of {args.repeat}, {args.clock} time")
    print(f"{'path':58s} {'per state':>12s}")

    calls = 20000
    single = best_per_item(
        lambda: [coop.forward_acceleration(model, data, state, inp) for _ in range(calls)],
        calls, args.repeat)
    print(f"{'forward_acceleration, one call per state':58s} {single * 1e9:9.0f} ns")
    single_mf = best_per_item(
        lambda: [coop.forward_acceleration_matrix_free(model, data, state, inp)
                 for _ in range(calls)], calls, args.repeat)
    print(f"{'forward_acceleration_matrix_free, one call per state':58s} {single_mf * 1e9:9.0f} ns")
    rows = state.to_array()
    from_array = best_per_item(
        lambda: [coop.forward_acceleration(model, data, coop.ObjectState.from_array(rows), inp)
                 for _ in range(calls)], calls, args.repeat)
    print(f"{'ObjectState.from_array + forward_acceleration':58s} {from_array * 1e9:9.0f} ns")

    for n in (1, 100, 10000, 100000):
        q = rng.normal(size=(n, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        states = np.hstack([rng.normal(size=(n, 3)), q, rng.normal(size=(n, 6))])
        repeat = args.repeat if n <= 10000 else max(3, args.repeat // 2)
        inner = max(1, 20000 // n)
        for matrix_free in (False, True):
            per_state = best_per_item(
                lambda: [coop.forward_acceleration_batch(model, states, inp, matrix_free=matrix_free)
                         for _ in range(inner)], inner * n, repeat)
            label = f"forward_acceleration_batch, n = {n}" + (", matrix_free" if matrix_free else "")
            print(f"{label:58s} {per_state * 1e9:9.0f} ns")


if __name__ == "__main__":
    main()
