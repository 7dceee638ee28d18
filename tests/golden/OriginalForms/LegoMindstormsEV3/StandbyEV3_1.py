#!/usr/bin/env python3
# generated from OriginalForms.commonlang by colc 0.1.0 for (LegoMindstormsEV3, EV3_1) -- do not edit
from time import monotonic, sleep
from ev3dev2.motor import MoveTank

# Robot configuration EV3_1
LEFT_MOTOR_PORT = "outA"
RIGHT_MOTOR_PORT = "outB"
TOUCH_PORT = "in1"
ULTRASONIC_PORT = "in2"
GYRO_PORT = "in3"
COLOR_PORT = "in4"
DRIVE_SPEED_PERCENT = 50
TURN_MS_PER_DEGREE = 7
SEEING_DISTANCE_CM = 20
MQTT_QUEUE_LIMIT = 32
MQTT_PAYLOAD_LIMIT = 1024
MQTT_MAX_BACKOFF_S = 30
MQTT_CONNECT_TIMEOUT_S = 5

# Robot kind LegoMindstormsEV3
# Devices, opened on first use; sensor values as of the last ReadSensors().
_tank = None
_devices = {}
touched = False
distance_cm = 255


def tank():
    global _tank
    if _tank is None:
        _tank = MoveTank(LEFT_MOTOR_PORT, RIGHT_MOTOR_PORT)
    return _tank


def wait_until(deadline):
    """Sleep until monotonic() reaches deadline (at once when it has)."""
    left = deadline - monotonic()
    if left > 0:
        sleep(left)


def Idle(time):
    """Stand still, motors braked, for time milliseconds."""
    end = monotonic() + time / 1000.0
    if time > 0:
        tank().off(brake=True)
        wait_until(end)


def setup():
    pass


def loop():
    # the script has no loop(): after its setup the robot idles (docs/language.md#loop-and-setup)
    import time
    time.sleep(0.1)


def blink(times):
    Idle(times)


def main():
    setup()
    try:
        while True:
            loop()
    except KeyboardInterrupt:
        pass
    finally:
        # never leave the motors running when the program ends
        if _tank is not None:
            _tank.off()


if __name__ == "__main__":
    main()
