# Wrong-side start, standing; the trial's scene 25 % brighter, white balance −6 Cb, +6 Cr (docs/trials.md).
base: wrong-side-head
trial_light: {exposure: 1.25, white_balance: [-6, 6]}
