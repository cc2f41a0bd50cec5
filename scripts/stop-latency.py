#!/usr/bin/env python3
"""How long `wgsph run` takes to stop after Ctrl-C, at several moments of a run.

For each delay, starts `wgsph run SCENE --outputs none` into a fresh folder, waits until the run
holds its folder's lock (pipelines built, stepping begins), waits the delay, sends SIGINT and
measures the time until the process has exited. Ends with one line per delay and the largest.

    scripts/stop-latency.py SCENE [--delays 1,3,7,11] [--wgsph target/release/wgsph]
"""

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time


def one_stop(wgsph, scene, delay, extra):
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "run")
        run = subprocess.Popen(
            [wgsph, "run", scene, "--quiet", "--outputs", "none", "--out", out, *extra],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        while not os.path.exists(os.path.join(out, ".wgsph.lock")):
            if run.poll() is not None:
                sys.exit(f"the run ended before it began stepping: {run.stderr.read()}")
            time.sleep(0.01)
        time.sleep(delay)
        if run.poll() is not None:
            sys.exit(f"the run finished within {delay} s; pick a longer scene or a shorter delay")
        asked = time.monotonic()
        run.send_signal(signal.SIGINT)
        said = run.communicate()[1].strip().splitlines()
        took = time.monotonic() - asked
        return took, run.returncode, said[-1] if said else ""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--delays", default="1,3,7,11", help="seconds after stepping begins")
    parser.add_argument("--wgsph", default="target/release/wgsph")
    parser.add_argument("extra", nargs="*", help="more options for wgsph run (after --)")
    args = parser.parse_args()
    delays = [float(d) for d in args.delays.split(",")]
    rows = []
    for delay in delays:
        print(f"stop-latency: SIGINT {delay:g} s into {args.scene}", file=sys.stderr)
        took, status, message = one_stop(args.wgsph, args.scene, delay, args.extra)
        rows.append((delay, took, status, message))
    print(f"{'delay (s)':>10} {'stopped after (s)':>18} {'exit':>5}  message")
    for delay, took, status, message in rows:
        print(f"{delay:>10g} {took:>18.3f} {status:>5}  {message[:100]}")
    print(f"largest: {max(r[1] for r in rows):.3f} s over {len(rows)} stops")


if __name__ == "__main__":
    main()
