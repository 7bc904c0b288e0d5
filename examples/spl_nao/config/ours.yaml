# Our configuration: the thesis' (thesis.yaml) with the view filter's motion model made twin-aware —
# F^R rotates each view particle about the camera of the twin of the estimate it is nearest to — so the
# feature's confidences permute exactly with the twins (docs/room-awareness.md, "twin-aware F^R"), and
# with the teammates' ball fused in by the SPL/NAO example (team_ball). Every key not listed keeps the
# library default, which for the room-awareness is the thesis' final configuration.
#
# docs/trials.md compares both files over the scenarios of Table 4.1.

room_awareness:
  twin_aware_motion: true  # F^R about the nearest twin's camera (our addition to §3.5.2)
  cylinder:
    radius: 4          # m (§3.4.1)
    rows: 2
    columns: 26
  filter:
    particles: 100     # view particles (§4.2)
    distance:
      kind: ssd        # d_ssd (eq. 3.21)
    motion:
      model: about_camera  # F^R (eq. 3.26–3.31)
      alpha: 0.02      # rad per cycle (§4.3)
    resample_rate: 0.02
    injection: true
    injection_rate: 0.01
team_ball:
  sigma: 0.5           # m, own minus teammate's world ball position, both errors together
