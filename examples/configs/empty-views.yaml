# The trail model's presence refitted on views without a trail, for a robot that must say "no
# trail" where there is none and keep seeing the trail on views seconds apart. The presence
# weights are a logistic fit (tools/fit/presence_weights.py) of YCOR's trail frames (tuning
# split, sway views from a cold start and after learning, and the runs of stills) against its
# 20 lawn-like empty views from a cold start and after a cut, each weight held to the sign its
# cue must have (more contrast or evidence never lowers the presence); the bias then raised by 1
# on the tuning split. A first appearance is learned only from 3 frames at presence 0.9 or above,
# and a narrower centre sample is tried while the first finds no trail (docs/results.md, "The
# presence refitted on empty views").
# Measured on YCOR's report split, 5 seeds, against the defaults: false alarms on the 22 empty
# views from a cold start 66.7% -> 40%, runs of stills 63.9% -> 75%, sway unchanged. The empty
# views were part of the fit: on halves of them held out, 62-70% -> 37-41%.
# Not the default: behind a vehicle mask of 20-25% of the frame's height the demo's trail is then
# found late (docs/results.md).
trail:
  presence_bias: 3.86
  presence_contrast: 0
  presence_texture: 0.46
  presence_pheromone: 0.67
  presence_bottom: -0.72
  presence_agreement: 0
  presence_interior: 0
  presence_learned: 0.28
  presence_similarity: -2.32
  presence_vegetation: -6.75
  presence_greener_flanks: 0.94
  confirm_presence: 0.9
  cold_start_narrow: 0.15
