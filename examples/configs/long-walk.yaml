# Longer walks that stay on the trail: 40 steps per p-ant steered by the learned trail colours
# (the appearance behaviour and the appearance boundary of the centre behaviour), a blurred
# field input that forms a region the size of the trail's near part, and the evidence-weighted
# field input. Chosen on the YCOR sway tuning split (docs/results.md): a larger blob (coverage)
# and fewer false alarms than the defaults, lower success; on the embedded demo sequence, whose
# trail edges are far more conspicuous than YCOR's, the field splits along the two edges and
# success falls (docs/model.md, section 10).
swarm:
  iterations: 40
  alpha_greedy: 1.5
  alpha_track: 0.35
  alpha_ahead: 0.4
  alpha_commit: 0.9
  alpha_appearance: 3.7
  gamma0: 5
  gamma_decay: 0.985
  centre_threshold: 0.45
  centre_max_scan: 80
  centre_boundary: appearance
  lambda: 0.05
field:
  input_blur: 0.02
  coupling: 0.25
  input_gain: 1.7
  sigma_inhibition: 0.085
  evidence: appearance
  evidence_full: 0.45
