# Correct start, standing; the trial's scene 25 % darker, white balance +6 Cb, −6 Cr: any command is a
# false alarm (docs/trials.md).
base: correct-start
trial_light: {exposure: 0.75, white_balance: [6, -6]}
