"""Putting firmware on a board: avrdude, the `avrdude` deployer, serial ports."""
