# A field that can let go: the field's input is weighted by the frame's trail evidence (how much
# more trail-coloured the pixels the p-ants marked are than the frame), so views without a trail
# stop producing a blob. Measured (docs/results.md): false alarms on views without a trail fall
# from 100% to about 10% of frames, at the price of success on trail views (sway protocol).
field:
  evidence: appearance
