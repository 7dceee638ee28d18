"""The micro:bit targets (package data): micropython_microbit/."""
