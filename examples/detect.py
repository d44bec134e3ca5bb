"""Detects the trail in the embedded demo sequence and prints where it is, then scores a fresh
detector against the demo's ground truth.   PYTHONPATH=build/python python3 examples/detect.py

Frames are uint8 BGR arrays (H, W, 3) of any size, as OpenCV's cv2.VideoCapture.read() returns.
"""
import trailswarm

detector = trailswarm.Detector({"seed": 3})  # or Detector("my.yaml"), Detector(Config(...))
for frame, _ in trailswarm.DemoSequence(60):  # (frame, ground-truth trail mask) pairs
    result = detector.process(frame)
    if result.found:
        x, y = result.centroid
        print(f"frame {result.frame_index}: trail at ({x:.0f}, {y:.0f}), "
              f"{result.orientation_deg:+.1f} deg, {result.area:.0f} px")
field = result.maps["field"]  # float32 at map size, like every debug map
print(f"field {field.shape}, max {field.max():.2f}; mask {result.mask.shape}")

tally = trailswarm.evaluate(trailswarm.DemoSequence(60), config={"seed": 3}, warm_up=20)
print(f"success {tally.rate_percent:.1f}% ({tally.successes} of {tally.counted} frames)")
