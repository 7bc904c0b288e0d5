# Wrong-side start, standing, in a trial whose light is not the training's: the scene 25 % darker and
# the white balance shifted by +6 Cb, −6 Cr levels from the trial's start (docs/trials.md).
base: wrong-side-head
trial_light: {exposure: 0.75, white_balance: [6, -6]}
