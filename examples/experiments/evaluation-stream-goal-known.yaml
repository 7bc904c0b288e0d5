# The evaluation stream (thesis §4.2) recorded with the goal identity known: the localization's sensor
# resetting is gated (§3.6.2), so that its estimate stays on the true twin as the thesis' recording
# assumes — the filter experiments measure the view filter, not the localization (docs/experiments.md).
base: evaluation-stream
name: evaluation-stream-goal-known
goal_known: true
