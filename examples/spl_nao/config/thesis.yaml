# The visual room-awareness as the thesis configured it for its closed-loop experiments (§4.3), and
# nothing else: motion noise α = 0.02 and resample rate 0.02 with injection on, the SSD distance d_ssd
# and the motion model F^R, on the virtual wall of §3.4.1 with the particle count of §4.2. F^R rotates
# every view particle about the one estimated camera, as the thesis does (no twin_aware_motion section).
#
# The keys marked "thesis mode" set the thesis' value where the library's default is an addition of
# ours (docs/configuration.md, "The default configuration"): view confidences that count particles,
# constant motion noise, untrained tiles that hold the empty histogram, and, where the goal is known,
# injection gated by the goal confidences. tests/config/thesis_mode_test.cpp
# loads this file and checks every key against the thesis.
#
# The behaviour trains the background whenever the robot is up, in play and localized, whatever the
# room-awareness says (no controller.ambiguity_pause section): the thesis' policy, and the cause of its
# failed trials (§4.3). Load with reorient::load_robot_config(path), or pass the file to
# `reorient trials --config`.

room_awareness:
  cylinder:
    radius: 4          # m, radius of the virtual cylindrical wall about the field centre (§3.4.1, Fig. 3.7)
    rows: 2            # tile rows on the wall (§3.4.1: 52 tiles in two rows)
    columns: 26        # tile columns per row (§3.4.1; Fig. 4.16: two rows, twenty-six columns)
  filter:
    particles: 100     # view particles N of the background filter (§4.2, Fig. 4.9: 100 particles)
    distance:
      kind: ssd        # view distance: per-tile SSD of colour histograms, d_ssd (eq. 3.21; §4.3)
      unseen: empty    # thesis mode: an untrained tile holds the empty histogram (§3.4.3, eq. 3.23)
    motion:
      model: about_camera  # F^R, rotation about the estimated robot location (eq. 3.26–3.31; §4.3)
      alpha: 0.02      # rad per cycle, σ of the normal motion noise α (§4.2.3, §4.3)
      alpha_per_radian: 0  # thesis mode: α is constant (§4.2.3)
      alpha_per_metre: 0   # thesis mode: α is constant (§4.2.3)
    resample_rate: 0.02  # fraction of N resampled per cycle (§4.2.5.1, §4.3: two of one hundred)
    injection: true    # inject particles at the distance minima (§4.2.5.3, §4.3: active injection)
    injection_rate: 0.01  # fraction of N injected per cycle (§3.5.4: one percent)
  confidence:
    measure: counts    # thesis mode: view confidences count the particles near each view point (§3.6, §3.6.1)
controller:
  injection_gate: goal_confidences  # thesis mode: with the goal known, inject by the goal confidences (§3.6.2)
