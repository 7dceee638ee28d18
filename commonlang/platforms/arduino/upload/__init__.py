"""Putting firmware on a board (the Arduino IDE's "upload"): avrdude, the `avrdude`
deployer, serial ports."""
