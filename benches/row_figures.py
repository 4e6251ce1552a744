#!/usr/bin/env python3
"""The figures of a game-sweep row that `beerpong summarize` does not give.

    benches/row_figures.py benches/results/a0bbba2-seed-seed-model.jsonl.gz

Reads game lines (plain or gzipped JSON lines; the first line of an index
counts, as in `summarize`, which gives the hit rates and the throws to
clear) and prints: the landing along the throw (from the robot's base
through the target's true rim centre), every miss from the fourth throw,
how far the let-go reading and the landing seen were from the world's,
and the pick-to-release cycle. Analysis of
recorded results only: nothing here runs the simulation.
"""
import gzip
import json
import math
import statistics as st
import sys


def lines(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        for line in f:
            if line.strip():
                yield json.loads(line)


def quantile(xs, q):
    xs = sorted(xs)
    return xs[max(0, math.ceil(q * len(xs)) - 1)]


def along_across(t):
    """The landing's offset from the target's rim along and across the throw (m)."""
    (lx, ly), (rx, ry) = t["landing"], t["target_rim"]
    r = math.hypot(rx, ry)
    ux, uy = rx / r, ry / r
    return (lx - rx) * ux + (ly - ry) * uy, -(lx - rx) * uy + (ly - ry) * ux


def hit(t):
    return t["landed_cup"] is not None


def main(paths):
    games = {}
    for p in paths:
        for g in lines(p):
            games.setdefault(g["index"], g)
    ok = [games[i] for i in sorted(games) if not games[i].get("error")]
    failed = len(games) - len(ok)
    cleared = [g["throws_to_clear"] for g in ok if g["cleared"]]
    slowest = max(cleared, default="—")
    print(f"games {len(games)}, failed {failed}, cleared {len(cleared)}, the slowest in {slowest}")
    along, misses = [], []
    for g in ok:
        for i, t in enumerate(g["throw_log"][3:], start=3):
            a = along_across(t) if t.get("landing") and t.get("target_rim") else None
            if a:
                along.append(a[0])
            if not hit(t):
                misses.append((g["index"], i + 1, t.get("target_cup"), t.get("swing"), a))
    if along:
        print(f"along the throw from the fourth: mean {100 * st.mean(along):+.2f} cm, "
              f"sd {100 * st.pstdev(along):.2f} cm")
    for idx, throw, cup, swing, a in misses:
        off = f"along {100 * a[0]:+.1f} cm, across {100 * a[1]:+.1f} cm" if a else "no landing"
        print(f"  miss: game {idx} throw {throw} cup {cup} ({swing} swing): {off}")
    seen(ok)
    cycles(ok)


def seen(games):
    let_go, landing = [], []
    for g in games:
        late = g["world"]["release_jitter_s"]
        for t in g["throw_log"]:
            fit = t.get("observed_fit") or {}
            if fit.get("let_go_late_s") is not None:
                let_go.append(abs(fit["let_go_late_s"] - late))
            if t.get("observed_landing") and t.get("landing"):
                landing.append(math.dist(t["observed_landing"], t["landing"]))
    if let_go:
        print(f"let-go read: median {1e3 * st.median(let_go):.2f} ms from the world's, "
              f"90th pct {1e3 * quantile(let_go, 0.9):.2f} ms")
    if landing:
        print(f"landing seen: median {1e3 * st.median(landing):.1f} mm from the truth, "
              f"90th pct {1e3 * quantile(landing, 0.9):.1f} mm, worst {1e3 * max(landing):.0f} mm")


def cycles(games):
    cycle = [t["cycle_s"]["total"] for g in games for t in g["throw_log"] if t.get("cycle_s")]
    between = [t["since_last_release_s"]["total"] for g in games for t in g["throw_log"]
               if t.get("since_last_release_s")]
    if cycle:
        print(f"cycle (pick to release): median {st.median(cycle):.2f} s, 90th pct "
              f"{quantile(cycle, 0.9):.2f} s, worst {max(cycle):.2f} s, "
              f"{sum(c > 3.5 for c in cycle)} of {len(cycle)} over 3.5 s")
    if between:
        print(f"release to release: median {st.median(between):.2f} s, 90th pct "
              f"{quantile(between, 0.9):.2f} s, worst {max(between):.2f} s")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
