"""The Python back end (ev3dev, and any Python robot)."""
