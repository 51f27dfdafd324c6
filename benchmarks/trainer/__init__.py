"""The trainer: learning curves, replay and update speed, exploration and prioritisation diagnostics."""
