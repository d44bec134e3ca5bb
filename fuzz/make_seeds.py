#!/usr/bin/env python3
"""Writes the hand-made seed inputs of the fuzz corpus (run from the repository root:
python3 fuzz/make_seeds.py build-robust/trailswarm). libFuzzer grows the corpus from these;
the committed corpus is these seeds plus the inputs it kept (merged with -merge=1)."""
import os
import random
import subprocess
import sys

root = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    os.makedirs(f"{root}/corpus/{target}", exist_ok=True)
    with open(f"{root}/corpus/{target}/seed_{name}", "wb") as f:
        f.write(data)


# config: first byte 0 = YAML, 1 = JSON
dump = subprocess.run([sys.argv[1], "config", "--dump"], capture_output=True, check=True).stdout
write("config", "defaults.yaml", b"\0" + dump)
write("config", "partial.yaml", b"\0model: base\nswarm:\n  rounds: 17\n  lambda: 0.25\n"
      b"conspicuity:\n  centre_levels: [1, 2]\n  normalisation: minmax\nmotion:\n  enabled: false\n")
write("config", "frame.yaml", b"\0frame:\n  processing_width: 100\n  map_width: 50\n"
      b"  max_input_pixels: 1000\nfield:\n  input_gain: .nan\n")
write("config", "run.json", b'\1{"model": "base", "swarm": {"rounds": 17, "lambda": 0.25}, '
      b'"field": {"input_gain": 0.75}, "conspicuity": {"centre_levels": [1, 2]}}')
write("config", "types.json", b'\1{"seed": 3, "motion": {"enabled": true, "scale": 1e999}, '
      b'"output": {"threshold_mode": "relative"}, "frame": {"map_width": "wide"}}')

# detector: 16-byte header (see fuzz_detector.cpp), then pixel bytes
rng = random.Random(7)


def header(type_sel, cols, rows, flags, pw=32, ph=32, mw=0, mh=0, rounds=3, iters=10, batch=0,
           steps=1, levels=0, limit=1, seed=1):
    return bytes([type_sel, cols, rows, flags, pw, ph, mw, mh, rounds, iters, batch, steps,
                  levels, limit, seed, 0])


trail = bytearray()
for y in range(24):
    for x in range(32):
        on = abs(x - 16 + (y - 12) // 3) < 4
        trail += bytes([90, 140, 170]) if on else bytes([40, 120, 60])
write("detector", "trail_32x24", header(0, 32, 24, 1 | 4, pw=32, ph=32, mw=0, mh=0) + trail)
write("detector", "noise_48x40", header(1, 48, 40, 2 | 4 | 32, pw=48, ph=40, mw=8, mh=4)
      + bytes(rng.randrange(256) for _ in range(600)))
write("detector", "flat_1x1", header(2, 1, 1, 0) + bytes([10, 200, 30]))
write("detector", "grey", header(4, 20, 10, 0) + bytes(range(200)))
write("detector", "rgba", header(5, 8, 8, 0) + bytes(range(256)))
write("detector", "deep", header(6, 8, 8, 0) + bytes(range(0, 256, 3)))
write("detector", "float", header(7, 8, 8, 0) + b"\xff\xff\xff\x7f" * 8)
write("detector", "empty", header(0, 0, 9, 0) + b"\1\2\3")
write("detector", "limit", header(0, 40, 40, 0, limit=4) + b"\1\2\3")
write("detector", "external", header(0, 32, 24, 128 | 16 | 1, seed=9) + trail)
write("detector", "variants", header(3, 64, 48, 2 | 8 | 64, pw=64, ph=48, mw=20, mh=10,
                                     batch=3, steps=3, levels=1 | 4) + trail)
