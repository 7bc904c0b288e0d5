# Our configuration (ours.yaml) with the twin contrast replaced by the twin likelihood: evidence that
# needs a positive match of the twin it supports, with the verdict "unknown" when the view matches no
# twin's expectation (docs/room-awareness.md, "Evidence that knows what it has not seen"). The view
# confidences count only while a twin is confirmed (gate), and training pauses while the estimate is
# contradicted (pause_training). docs/trials.md ("Evidence with a 'none of these'") measures it beside
# ours.yaml; it is not yet the better of the two in realistic conditions.

room_awareness:
  twin_likelihood:
    gate: {}
    pause_training: {}
  twin_aware_motion: {}
  training_guard:
    max_distance: 0.15
controller:
  ambiguity_pause: {}
