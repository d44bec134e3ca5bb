#!/usr/bin/python3
"""Fits the trail model's presence weights (trail.presence_*) from `trailswarm eval --frames-csv`.

A logistic regression of "a trail is in view" on the frame's presence cues (the cue_* columns),
over five groups of frames, each weighted equally:
  trail, cold start:  the first 3 frames of each sway view, before an appearance is learned;
  trail, learned:     every 4th later frame of each sway view;
  trail, runs:        every learned frame of the runs of stills (each a new view of the trail);
  empty, cold start:  the first 3 frames of each empty view, before an appearance is learned;
  empty, learned:     the empty middle third of each cut sequence, with the first view learned.
The views named by --not-empty (stills whose labels miss a plain trail) are left out of the empty
groups; so are the no-trail protocol's views in the sway file. The weights are printed as a
configuration, the bias raised by --bias-shift. The inputs come from (docs/model.md, "Presence"):

  trailswarm eval --dataset ycor:DIR --select tune --protocol sway,no-trail --methods adaptive --runs 1 --frames-csv sway.csv
  trailswarm eval --dataset ycor:DIR --select tune --protocol runs --ego-mask auto --methods adaptive --runs 1 --frames-csv runs.csv
  trailswarm eval --dataset ycor:DIR --protocol no-trail --methods adaptive --runs 1 --frames-csv empty.csv
  trailswarm eval --dataset ycor:DIR --select tune,stride:2 --protocol cut --frames 30 --methods adaptive --runs 1 --frames-csv cut.csv
"""
import argparse
import collections
import csv

import numpy as np

CUES = ["contrast", "texture", "pheromone", "bottom", "agreement", "interior", "learned",
        "similarity", "vegetation", "greener_flanks"]
# The sign each weight may take (0: either), so that the model says what its cues mean even
# beyond the frames it was fitted on: more evidence inside the shape, more contrast with its
# flanks, closer agreement with the learned trail colours never lower the presence, and a greener
# interior or one more like its flanks never raises it. A weight the fit would give the other
# sign is held at 0 (a cue that says nothing the others do not).
SIGNS = {"contrast": 1, "agreement": 1, "interior": 1, "similarity": -1, "vegetation": -1}
COLD_FRAMES = 3


def views(path):
    """The adaptive method's frames of one run, per view, in frame order."""
    by_view = collections.defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["method"] == "adaptive" and row["run"] == "0":
                by_view[row["sequence"]].append(row)
    if not by_view:
        raise SystemExit(f"{path}: no frames of the adaptive method")
    return by_view


def iid(view):
    return int(view.rsplit("iid", 1)[1])


def usable(row):  # a frame whose shape holds pixels (others are judged absent outright)
    return row["cue_interior"] not in ("", "nan") and float(row["cue_interior"]) != 0


def learned(row):
    return float(row["cue_learned"]) == 1


def fit_free(x, y, w, ridge=0.02, iterations=60):
    """Newton's method on the weighted log-loss, cues standardised; returns bias, weights."""
    mean, scale = x.mean(0), x.std(0) + 1e-9
    a = np.c_[np.ones(len(x)), (x - mean) / scale]
    beta = np.zeros(a.shape[1])
    penalty = ridge * np.eye(len(beta))
    penalty[0, 0] = 0
    for _ in range(iterations):
        p = 1 / (1 + np.exp(-a @ beta))
        gradient = a.T @ (w * (p - y)) + penalty @ beta
        hessian = (a * (w * p * (1 - p))[:, None]).T @ a + penalty
        beta -= np.linalg.solve(hessian, gradient)
    weights = beta[1:] / scale
    return beta[0] - np.sum(weights * mean), weights


def fit(groups):
    """The fit with SIGNS: the weights of the wrong sign held at 0, one at a time, worst first."""
    x = np.array([[float(r["cue_" + c]) for c in CUES] for g in groups.values() for r in g[1]])
    y = np.array([g[0] for g in groups.values() for _ in g[1]], dtype=float)
    w = np.concatenate([np.full(len(g[1]), 1.0 / len(g[1])) for g in groups.values()])
    free = list(range(len(CUES)))
    while True:
        bias, fitted = fit_free(x[:, free], y, w)
        weights = np.zeros(len(CUES))
        weights[free] = fitted
        wrong = [(weights[i] * SIGNS.get(CUES[i], 0) * np.std(x[:, i]), i) for i in free]
        worst = min(wrong)
        if worst[0] >= 0:
            return bias, weights
        free.remove(worst[1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    for name in ("sway", "runs", "empty", "cut"):
        parser.add_argument(name, help=f"the {name} command's --frames-csv (the header)")
    parser.add_argument("--not-empty", default="500,501", help="iids left out of the empty views")
    parser.add_argument("--bias-shift", type=float, default=0.0)
    args = parser.parse_args()
    not_empty = {int(i) for i in args.not_empty.split(",") if i}
    sway, runs, empty, cut = (views(p) for p in (args.sway, args.runs, args.empty, args.cut))
    sway = {v: rows for v, rows in sway.items() if not v.startswith("no-trail/")}
    # The cut protocol cuts view v to the empty still at v's iid modulo the number of empty stills.
    empties = sorted(iid(v) for v in empty)
    cut_to = {v: empties[iid(v) % len(empties)] for v in cut}
    cold = lambda rows: [r for r in rows[:COLD_FRAMES] if usable(r) and not learned(r)]
    groups = {
        "trail, cold start": (1, [r for rows in sway.values() for r in cold(rows)]),
        "trail, learned": (1, [r for rows in sway.values() for r in rows[COLD_FRAMES::4]
                               if usable(r) and learned(r) and r["counted"] == "1"]),
        "trail, runs": (1, [r for rows in runs.values() for r in rows
                            if usable(r) and learned(r) and r["counted"] == "1"]),
        "empty, cold start": (0, [r for v, rows in empty.items() if iid(v) not in not_empty
                                  for r in cold(rows)]),
        "empty, learned": (0, [r for v, rows in cut.items() if cut_to[v] not in not_empty
                               for r in rows[len(rows) // 3:2 * len(rows) // 3]
                               if usable(r) and learned(r)]),
    }
    for name, (_, rows) in groups.items():
        if not rows:
            raise SystemExit(f"no frames for the group '{name}'")
        print(f"# {name}: {len(rows)} frames")
    bias, weights = fit(groups)
    print("trail:")
    print(f"  presence_bias: {bias + args.bias_shift:.2f}")
    for cue, weight in zip(CUES, weights):
        print(f"  presence_{cue}: {weight:.2f}")


if __name__ == "__main__":
    main()
