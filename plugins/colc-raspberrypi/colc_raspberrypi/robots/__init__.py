"""The Raspberry Pi robot library: RaspberryPi.xml (the robot kind) and
ExampleRaspberryPiRobot.xml (a configuration), registered under `colc.robots`."""
