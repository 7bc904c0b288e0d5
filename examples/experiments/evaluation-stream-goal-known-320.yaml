# evaluation-stream-goal-known.yaml at 320 × 240 (the parameter study's resolution point).
base: evaluation-stream
name: evaluation-stream-goal-known-320
goal_known: true
width: 320
height: 240
