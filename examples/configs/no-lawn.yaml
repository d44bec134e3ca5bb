# The vegetation cues of the trail model's presence (is the shape's interior green vegetation,
# and greener beside it than inside?), so that an open lawn is not taken for a trail from a cold
# start. They are the defaults since 2026-12-25 (docs/results.md, "The vegetation cues as the
# default"); this file is kept so that scripts naming it still work, and changes nothing.
# Without them: presence_vegetation: 0 and presence_greener_flanks: 0.
trail:
  presence_vegetation: -6
  presence_greener_flanks: 4
