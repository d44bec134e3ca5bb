# For views that change from one frame to the next (a camera that jumps, stills seconds apart):
# the learned appearance forgotten after one frame without a trail, so that the next view is
# judged from its own colours at once. Measured with the vegetation cues (then no-lawn.yaml, now
# the defaults; docs/results.md): YCOR's runs of consecutive stills with the ego mask 47% -> 72%
# success (constant 81%), false alarms from a cold start 100% -> 31%, sway unchanged; after a cut
# the false alarms stay at 30% (the vegetation cues alone: 17%). Since the paired histograms
# (1678cbd): runs 60% -> 76%, false alarms from a cold start 68%.
trail:
  forget_after: 1
