"""The platforms colc ships, each one package built on the plug-in SDK
(commonlang.platform) and registered through the same entry points as a platform
installed from outside (pyproject.toml; docs/plugins.md):

    arduino   Arduino boards (the Shield-Bot on an Uno, the WiFi Shield-Bot on an
              ESP8266): sketch target, avr-gcc build, avrdude, simavr, serial ports
    ev3dev    LEGO EV3 bricks on ev3dev: Python target, SSH deployer, the program on
              python-ev3dev2 over a fake sysfs

Nothing outside this package names a platform; a platform imports only the SDK and
the core below it (checked by the layer contracts in pyproject.toml).
"""
