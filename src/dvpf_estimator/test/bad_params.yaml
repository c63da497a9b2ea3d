tracker: {gate_sigma: lots}
