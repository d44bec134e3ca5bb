#!/usr/bin/env python3
"""The embedded demo's region against its ground truth, through the Python module.

Prints the paper's success and the trail region's IoU (median, mean) over the demo's frames after
a 20-frame warm-up, as docs/results.md ("The demo's region covers the grass") quotes them:

    python3 tools/fit/demo_region.py --module build/python [--config F]

Debian's python3 (with NumPy) and a build's module directory (build/python) are needed.
"""
import argparse
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--module", required=True, help="the folder holding the trailswarm module")
    parser.add_argument("--config", help="YAML or JSON configuration over the defaults")
    parser.add_argument("--frames", type=int, default=240, help="demo frames (default 240)")
    args = parser.parse_args()
    sys.path.insert(0, args.module)
    import numpy as np
    import trailswarm

    sequence = trailswarm.DemoSequence(args.frames)
    detector = trailswarm.Detector(args.config)
    successes, ious = [], []
    for i in range(len(sequence)):
        frame, trail = sequence[i]
        result = detector.process(frame)
        if i < 20:
            continue
        successes.append(trailswarm.score_frame(result.mask, result.found, trail).success)
        truth, region = trail > 0, np.asarray(result.region) > 0
        ious.append((truth & region).sum() / max(1, (truth | region).sum()))
    print(f"success {100 * np.mean(successes):.1f}%, region IoU median {np.median(ious):.3f}, "
          f"mean {np.mean(ious):.3f} ({len(ious)} frames after 20)")


if __name__ == "__main__":
    main()
