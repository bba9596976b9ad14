"""Flown telemetry against the plan: tlog reading, per-arc metrics, target and track analysis."""
