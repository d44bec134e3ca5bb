# For views that change from one frame to the next (a camera that jumps, stills seconds apart):
# a frame the learned appearance finds no trail on is also fitted from its own colours, and where
# that fit shows a trail at presence 0.8 the scene has changed: the learned appearance is
# forgotten and the new one learned once confirmed (trail.research_presence; docs/model.md).
# Measured on YCOR's report split, 5 seeds, against the defaults (docs/results.md, "Checking the
# learned appearance against the frame's own"): runs of consecutive stills with the ego mask
# 63.9% -> 84.0% success, region IoU 0.436 -> 0.607 (constant 81.5%); sway, static and the 22
# empty views from a cold start unchanged; false alarms after a cut 33% -> 64%, which is why it
# is not the default. Until 2026-12-25 this preset set trail.forget_after: 1 (runs 77.1%, false
# alarms after a cut 67%).
trail:
  research_presence: 0.8
