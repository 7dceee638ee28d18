"""The `simavr` simulator: Arduino firmware run in simavr through a small C harness
(harness.py, avr_harness.c), alone (simulator.py) or in a fleet (fleet_member.py)."""
