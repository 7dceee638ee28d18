"""The micro:bit robot library: robot kinds and configurations (package data)."""
