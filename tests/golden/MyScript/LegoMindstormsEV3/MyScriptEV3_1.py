#!/usr/bin/env python3
# generated from MyScript.commonlang by colc 0.1.0 for (LegoMindstormsEV3, EV3_1) -- do not edit
from time import monotonic, sleep
from ev3dev2.motor import MoveTank, SpeedPercent
from ev3dev2.sensor.lego import TouchSensor, UltrasonicSensor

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


def sensor(kind, port):
    if port not in _devices:
        _devices[port] = kind(port)
    return _devices[port]


# The shortest times tank().on() and tank().off() have taken (None: not yet).
_on_s = _off_s = None


def drive(left_percent, right_percent, ms):
    # The call lasts ms from its start (docs/language.md#time). Starting and
    # stopping the motors take time too (a few sysfs writes each), so it sleeps
    # only what is left of ms after tank().on(), less what tank().off() takes
    # (the first time: what on() took). A drive too short to start and stop
    # the motors in leaves them stopped and only waits.
    global _on_s, _off_s
    end = monotonic() + ms / 1000.0
    if ms <= 0:
        return
    motors = tank()
    if _off_s is not None and ms / 1000.0 < _on_s + _off_s:
        wait_until(end)
        return
    starting = monotonic()
    motors.on(SpeedPercent(left_percent), SpeedPercent(right_percent))
    took = monotonic() - starting
    _on_s = took if _on_s is None else min(_on_s, took)
    wait_until(end - (_on_s if _off_s is None else _off_s))
    stopping = monotonic()
    motors.off()
    took = monotonic() - stopping
    _off_s = took if _off_s is None else min(_off_s, took)


def turn_time(degrees):
    # docs/language.md#integers-wrap: the product of two ints wraps to 32 bits
    # here as on the Shield-Bot (whose C++ ints do), so a turn by a huge angle
    # lasts as long, or does nothing, on every robot
    return (degrees * TURN_MS_PER_DEGREE + 0x80000000) % 0x100000000 - 0x80000000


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



def ReadSensors():
    """Read the touch and ultrasonic sensors; Touching*() and Seeing*() report what was
    read here."""
    global touched, distance_cm
    touched = sensor(TouchSensor, TOUCH_PORT).is_pressed
    distance_cm = sensor(UltrasonicSensor, ULTRASONIC_PORT).distance_centimeters


def Touching():
    """True when the touch sensor was pressed at the last ReadSensors()."""
    return touched


def MoveForward(time):
    """Drive forward for time milliseconds."""
    drive(DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, time)


def MoveBackward(time):
    """Drive backward for time milliseconds."""
    drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, time)


def TurnLeft(degrees):
    """Pivot left (counter-clockwise) on the spot by about degrees degrees."""
    drive(-DRIVE_SPEED_PERCENT, DRIVE_SPEED_PERCENT, turn_time(degrees))


def setup():
    pass


def loop():
    ReadSensors()
    if Touching():
        MoveBackward(500)
        TurnLeft(90)
    else:
        MoveForward(100)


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
