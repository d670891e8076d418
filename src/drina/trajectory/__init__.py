"""Robot-ready trajectories of a plan: smoothing, timing under the drives\x27 limits, wheel speeds, exports."""
