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


def _wrap(n):
    # CommonLang ints are 32-bit two's complement on every robot: wrap around
    return ((n + 0x80000000) & 0xFFFFFFFF) - 0x80000000


def _c_div(a, b, line=0):
    # CommonLang integer division truncates toward zero, as in C
    q = abs(a) // abs(b)
    return -q if (a < 0) != (b < 0) else q


def _c_mod(a, b, line=0):
    # CommonLang remainder takes the sign of the dividend, as in C
    r = abs(a) % abs(b)
    return -r if a < 0 else r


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


def Delay(time):
    """Wait time milliseconds, leaving the motors as they are."""
    if time > 0:
        wait_until(monotonic() + time / 1000.0)


def Log(text):
    """Print a line of text on the brick's console (stdout)."""
    print(text)


def setup():
    pass


def loop():
    n = 7
    m = 0
    m = _wrap(-n + _c_mod(_c_div(_wrap(3 * (n - 1)), 2), 5))
    m += 2
    if m > 0x7FFFFFFF:
        m -= 0x100000000
    m -= 1
    if m < -0x80000000:
        m += 0x100000000
    m = _wrap(m * 3)
    m = _c_div(m, 2)
    n += 1
    if n > 0x7FFFFFFF:
        n = -0x80000000
    n -= 1
    if n < -0x80000000:
        n = 0x7FFFFFFF
    flag = not n == m and n != 3 or n < m
    other = not (not (n > m and n <= m) or n >= 0)
    text = "n is " + str(n)
    text += "!"
    if flag or other:
        Log(describe(text, flag))
    inner = twice(n)
    Delay(inner)
    stop(m)


def describe(text, flag):
    if flag:
        return text + ", flagged"
    return text


def twice(x):
    return _wrap(x * 2)


def positive(x):
    return x > 0


def stop(m):
    if positive(m):
        return
    Idle(_wrap(-m))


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
