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


# colc's service layer (docs/runtime.md): work that goes on while the behaviour
# runs -- the MQTT link, for one -- registers a step in _services, and every wait
# point of the program (a drive's wait, Delay, Idle, between loop() passes) runs
# those steps, each within SERVICE_BUDGET_S, at least every SERVICE_SLICE_S.
# A program without a service sleeps its waits whole, as it always did.
_services = []
SERVICE_SLICE_S = 0.005
SERVICE_BUDGET_S = 0.003


def service(budget=SERVICE_BUDGET_S):
    """One bounded step of every service: each stops its work once budget
    seconds have passed (after at least one packet)."""
    for step in _services:
        step(budget)


def wait_until(deadline):
    """Wait until monotonic() reaches deadline (at once when it has), serving
    the services meanwhile; a step never runs past the deadline's budget, so a
    wait still ends on time (docs/language.md#time)."""
    left = deadline - monotonic()
    if not _services:
        if left > 0:
            sleep(left)
        return
    while True:
        service(min(SERVICE_BUDGET_S, max(left, 0.0)))
        left = deadline - monotonic()
        if left <= 0:
            return
        sleep(min(left, SERVICE_SLICE_S))
        left = deadline - monotonic()
        if left <= 0:
            return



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
            service()     # the service layer between passes (docs/runtime.md)
    except KeyboardInterrupt:
        pass
    finally:
        # never leave the motors running when the program ends
        if _tank is not None:
            _tank.off()


if __name__ == "__main__":
    main()
