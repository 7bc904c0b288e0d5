# Our configuration: the thesis' room-awareness (thesis.yaml, the library default) with seven components
# switched on by their sections —
#  - twin_aware_motion: F^R made twin-aware: each view particle rotates about the camera of the
#    estimate's twin it is nearest to, so the feature's confidences permute exactly with the twins;
#  - twin_contrast: evidence only while the hall itself tells the twins apart where the camera looks
#    (gate), so a hall that looks alike from both ends gives no command rather than a wrong one, and
#    the twin distances' own verdict fused next to the view confidences (evidence);
#  - training_guard: training rejects views that contradict established tiles, so a robot that is
#    wrong without knowing it (kidnapped) does not overwrite the hall it has learnt;
#  - controller.ambiguity_pause: the behaviour pauses training while the evidence is against the pose,
#    and (its silence part) trains on silent evidence only within a second of the last verdict, never
#    before the first;
#  - controller.streaks_through_silence: a cycle without evidence neither counts nor clears the flip and
#    purge streaks;
#  - controller.estimate_twin_injection: without the goal's identity, sensor resetting injects each
#    hypothesis on the estimate's own twin, so the localization no longer jumps between twins by itself
#    and only the commands change the twin;
# the reference MCL's sensor model with two components —
#  - sensor.camera_deviation: each frame weighed as seen through a camera pitched by the robot's
#    unrecorded tilt (13 pitches within ±3σ of a walking NAO's, σ 0.06 rad), so the tilt's shift of every
#    ground point of a frame no longer pulls the estimate off;
#  - sensor.line_distance_grid: the distance to the nearest line read from a 2 cm grid, which makes the
#    13 evaluations per particle affordable;
# and the teammates' ball fused in by the SPL/NAO example (team_ball). Keys not listed keep the library
# defaults (docs/configuration.md).
#
# docs/trials.md compares both files over the scenarios of Table 4.1.

room_awareness:
  twin_aware_motion: {}    # F^R about the nearest twin's camera (our addition to §3.5.2)
  twin_contrast:
    floor: 0.2             # τ of the contrast, SSD units
    gate:
      open_at: 0.2         # averaged twin contrast needed for evidence (docs/room-awareness.md)
    evidence:
      temperature: 0.05    # T of c_m ∝ exp(−D̄_m / T), SSD units
  training_guard:
    max_distance: 0.15     # SSD to an established tile above which a view is not learnt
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
controller:
  ambiguity_pause:         # no training while the evidence is against the pose
    silence: {}            # nor on silent evidence more than after_s (1 s) after the last verdict
  streaks_through_silence: {}  # silent cycles leave the flip and purge streaks as they are
  estimate_twin_injection: {}  # goal unknown: sensor resetting keeps the estimate's twin
team_ball:
  sigma: 0.5           # m, own minus teammate's world ball position, both errors together
sensor:
  camera_deviation: {}     # the robot's tilt integrated out of each frame (docs/localization.md)
  line_distance_grid: {}   # 2 cm grid of the distance to the nearest line
