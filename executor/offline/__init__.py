"""Offline tools over recordings: replay, re-simulation, diff, audit, regression."""
