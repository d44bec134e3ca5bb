# The trail model's presence also asks whether the shape's interior is green vegetation (and
# greener beside it than inside), so that an open lawn is not taken for a trail from a cold start.
# Measured (docs/results.md, "Views without a trail"; before the paired histograms of 1678cbd):
# false alarms on the 22 empty YCOR views from a cold start fall from 100% to 31%, after a cut
# from 30% to 17%, with the sway report split's success, IoU and heading unchanged. Since the
# paired histograms, whose interior evidence is larger, they fall to 67% only (docs/results.md,
# "The vegetation cues"). Not the default: a trail whose surface reads green (a grey
# road under a green colour cast) is judged absent, static views behind YCOR's vehicle mask lose
# a point of success, and behind a vehicle of 20% of the frame's height the demo's trail is
# judged absent on every frame (the defaults keep about half).
trail:
  presence_vegetation: -6
  presence_greener_flanks: 4
