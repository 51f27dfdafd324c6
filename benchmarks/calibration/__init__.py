"""Hand-eye calibration accuracy on simulated data."""
