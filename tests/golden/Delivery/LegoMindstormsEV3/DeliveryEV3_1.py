#!/usr/bin/env python3
# generated from Delivery.commonlang by colc 0.1.0 for (LegoMindstormsEV3, EV3_1) -- do not edit
from time import monotonic, sleep
from ev3dev2.motor import MoveTank, SpeedPercent
from ev3dev2.sensor.lego import TouchSensor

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



def GoTo(origin, destination):
    """Drive from room origin to room destination (a leg of a second); false when a bump
    on the way blocked it."""
    # a second forward, looking at the touch sensor every 20 ms: a bump means
    # the way is blocked, so back off and report the failure
    end = monotonic() + 1.0
    tank().on(SpeedPercent(DRIVE_SPEED_PERCENT), SpeedPercent(DRIVE_SPEED_PERCENT))
    while monotonic() < end:
        if sensor(TouchSensor, TOUCH_PORT).is_pressed:
            drive(-DRIVE_SPEED_PERCENT, -DRIVE_SPEED_PERCENT, 300)
            return False
        wait_until(min(monotonic() + 0.02, end))
    tank().off(brake=True)
    return True


def PickUp(item, room):
    """Pick item up from the floor of room."""
    tank().off(brake=True)
    wait_until(monotonic() + 0.2)


def PutDown(item, room):
    """Put the carried item down in room."""
    tank().off(brake=True)
    wait_until(monotonic() + 0.2)


def Idle(time):
    """Stand still, motors braked, for time milliseconds."""
    end = monotonic() + time / 1000.0
    if time > 0:
        tank().off(brake=True)
        wait_until(end)


def Log(text):
    """Print a line of text on the brick's console (stdout)."""
    print(text)


# Script Delivery
errands = 0
colc_at_hall = True
colc_at_kitchen = False
colc_at_lab = False
colc_at_office = False
colc_carrying_book = False
colc_carrying_cup = False
colc_free = True
colc_path_hall_kitchen = True
colc_path_hall_lab = True
colc_path_kitchen_hall = True
colc_path_kitchen_office = True
colc_path_lab_hall = True
colc_path_lab_office = True
colc_path_office_kitchen = True
colc_path_office_lab = True
colc_placed_book_hall = False
colc_placed_book_kitchen = False
colc_placed_book_lab = True
colc_placed_book_office = False
colc_placed_cup_hall = False
colc_placed_cup_kitchen = True
colc_placed_cup_lab = False
colc_placed_cup_office = False
colc_next = 0
colc_budget = 0


def setup():
    pass


def loop():
    global errands
    if errands == 0:
        errand()
        errands += 1
        if errands > 0x7FFFFFFF:
            errands = -0x80000000
        Log("errand done")
    Idle(500)


def errand():
    colc_achieve_1()
    colc_achieve_2()


def colc_goal(goal):
    if goal == 1:
        return colc_placed_cup_office
    if goal == 2:
        return colc_at_hall and colc_placed_book_kitchen
    return False


def colc_do(action, note):
    global colc_at_hall, colc_at_kitchen, colc_at_lab, colc_at_office, colc_carrying_book
    global colc_carrying_cup, colc_free, colc_path_hall_kitchen, colc_path_hall_lab
    global colc_path_kitchen_hall, colc_path_kitchen_office, colc_path_lab_hall
    global colc_path_lab_office, colc_path_office_kitchen, colc_path_office_lab
    global colc_placed_book_hall, colc_placed_book_kitchen, colc_placed_book_lab
    global colc_placed_book_office, colc_placed_cup_hall, colc_placed_cup_kitchen
    global colc_placed_cup_lab, colc_placed_cup_office
    done = False
    if action == 0:
        if not (colc_at_hall and colc_path_hall_kitchen):
            return False
        Log(note + "GoTo(hall, kitchen)")
        done = GoTo(0, 1)
        if done:
            colc_at_hall = False
            colc_at_kitchen = True
        else:
            Log("colc failed: GoTo(hall, kitchen)")
            colc_path_hall_kitchen = False
        return done
    if action == 1:
        if not (colc_at_hall and colc_path_hall_lab):
            return False
        Log(note + "GoTo(hall, lab)")
        done = GoTo(0, 3)
        if done:
            colc_at_hall = False
            colc_at_lab = True
        else:
            Log("colc failed: GoTo(hall, lab)")
            colc_path_hall_lab = False
        return done
    if action == 2:
        if not (colc_at_kitchen and colc_path_kitchen_hall):
            return False
        Log(note + "GoTo(kitchen, hall)")
        done = GoTo(1, 0)
        if done:
            colc_at_kitchen = False
            colc_at_hall = True
        else:
            Log("colc failed: GoTo(kitchen, hall)")
            colc_path_kitchen_hall = False
        return done
    if action == 3:
        if not (colc_at_kitchen and colc_path_kitchen_office):
            return False
        Log(note + "GoTo(kitchen, office)")
        done = GoTo(1, 2)
        if done:
            colc_at_kitchen = False
            colc_at_office = True
        else:
            Log("colc failed: GoTo(kitchen, office)")
            colc_path_kitchen_office = False
        return done
    if action == 4:
        if not (colc_at_office and colc_path_office_kitchen):
            return False
        Log(note + "GoTo(office, kitchen)")
        done = GoTo(2, 1)
        if done:
            colc_at_office = False
            colc_at_kitchen = True
        else:
            Log("colc failed: GoTo(office, kitchen)")
            colc_path_office_kitchen = False
        return done
    if action == 5:
        if not (colc_at_office and colc_path_office_lab):
            return False
        Log(note + "GoTo(office, lab)")
        done = GoTo(2, 3)
        if done:
            colc_at_office = False
            colc_at_lab = True
        else:
            Log("colc failed: GoTo(office, lab)")
            colc_path_office_lab = False
        return done
    if action == 6:
        if not (colc_at_lab and colc_path_lab_hall):
            return False
        Log(note + "GoTo(lab, hall)")
        done = GoTo(3, 0)
        if done:
            colc_at_lab = False
            colc_at_hall = True
        else:
            Log("colc failed: GoTo(lab, hall)")
            colc_path_lab_hall = False
        return done
    if action == 7:
        if not (colc_at_lab and colc_path_lab_office):
            return False
        Log(note + "GoTo(lab, office)")
        done = GoTo(3, 2)
        if done:
            colc_at_lab = False
            colc_at_office = True
        else:
            Log("colc failed: GoTo(lab, office)")
            colc_path_lab_office = False
        return done
    if action == 8:
        if not (colc_at_hall and colc_free and colc_placed_cup_hall):
            return False
        Log(note + "PickUp(cup, hall)")
        PickUp(4, 0)
        colc_free = False
        colc_placed_cup_hall = False
        colc_carrying_cup = True
        done = True
        return done
    if action == 9:
        if not (colc_at_kitchen and colc_free and colc_placed_cup_kitchen):
            return False
        Log(note + "PickUp(cup, kitchen)")
        PickUp(4, 1)
        colc_free = False
        colc_placed_cup_kitchen = False
        colc_carrying_cup = True
        done = True
        return done
    if action == 10:
        if not (colc_at_office and colc_free and colc_placed_cup_office):
            return False
        Log(note + "PickUp(cup, office)")
        PickUp(4, 2)
        colc_free = False
        colc_placed_cup_office = False
        colc_carrying_cup = True
        done = True
        return done
    if action == 11:
        if not (colc_at_lab and colc_free and colc_placed_cup_lab):
            return False
        Log(note + "PickUp(cup, lab)")
        PickUp(4, 3)
        colc_free = False
        colc_placed_cup_lab = False
        colc_carrying_cup = True
        done = True
        return done
    if action == 12:
        if not (colc_at_hall and colc_free and colc_placed_book_hall):
            return False
        Log(note + "PickUp(book, hall)")
        PickUp(5, 0)
        colc_free = False
        colc_placed_book_hall = False
        colc_carrying_book = True
        done = True
        return done
    if action == 13:
        if not (colc_at_kitchen and colc_free and colc_placed_book_kitchen):
            return False
        Log(note + "PickUp(book, kitchen)")
        PickUp(5, 1)
        colc_free = False
        colc_placed_book_kitchen = False
        colc_carrying_book = True
        done = True
        return done
    if action == 14:
        if not (colc_at_office and colc_free and colc_placed_book_office):
            return False
        Log(note + "PickUp(book, office)")
        PickUp(5, 2)
        colc_free = False
        colc_placed_book_office = False
        colc_carrying_book = True
        done = True
        return done
    if action == 15:
        if not (colc_at_lab and colc_free and colc_placed_book_lab):
            return False
        Log(note + "PickUp(book, lab)")
        PickUp(5, 3)
        colc_free = False
        colc_placed_book_lab = False
        colc_carrying_book = True
        done = True
        return done
    if action == 16:
        if not (colc_at_hall and colc_carrying_cup):
            return False
        Log(note + "PutDown(cup, hall)")
        PutDown(4, 0)
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_hall = True
        done = True
        return done
    if action == 17:
        if not (colc_at_kitchen and colc_carrying_cup):
            return False
        Log(note + "PutDown(cup, kitchen)")
        PutDown(4, 1)
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_kitchen = True
        done = True
        return done
    if action == 18:
        if not (colc_at_office and colc_carrying_cup):
            return False
        Log(note + "PutDown(cup, office)")
        PutDown(4, 2)
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_office = True
        done = True
        return done
    if action == 19:
        if not (colc_at_lab and colc_carrying_cup):
            return False
        Log(note + "PutDown(cup, lab)")
        PutDown(4, 3)
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_lab = True
        done = True
        return done
    if action == 20:
        if not (colc_at_hall and colc_carrying_book):
            return False
        Log(note + "PutDown(book, hall)")
        PutDown(5, 0)
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_hall = True
        done = True
        return done
    if action == 21:
        if not (colc_at_kitchen and colc_carrying_book):
            return False
        Log(note + "PutDown(book, kitchen)")
        PutDown(5, 1)
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_kitchen = True
        done = True
        return done
    if action == 22:
        if not (colc_at_office and colc_carrying_book):
            return False
        Log(note + "PutDown(book, office)")
        PutDown(5, 2)
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_office = True
        done = True
        return done
    if action == 23:
        if not (colc_at_lab and colc_carrying_book):
            return False
        Log(note + "PutDown(book, lab)")
        PutDown(5, 3)
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_lab = True
        done = True
        return done
    return False


def colc_search(goal, depth):
    global colc_at_hall, colc_at_kitchen, colc_at_lab, colc_at_office, colc_budget
    global colc_carrying_book, colc_carrying_cup, colc_free, colc_next, colc_placed_book_hall
    global colc_placed_book_kitchen, colc_placed_book_lab, colc_placed_book_office
    global colc_placed_cup_hall, colc_placed_cup_kitchen, colc_placed_cup_lab
    global colc_placed_cup_office
    if colc_goal(goal):
        return True
    colc_budget -= 1
    if colc_budget < -0x80000000:
        colc_budget = 0x7FFFFFFF
    if depth == 0 or colc_budget < 0:
        return False
    if colc_at_hall and colc_path_hall_kitchen:
        was0 = colc_at_hall
        was1 = colc_at_kitchen
        colc_at_hall = False
        colc_at_kitchen = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_hall = was0
        colc_at_kitchen = was1
        if found:
            colc_next = 0
            return True
    if colc_at_hall and colc_path_hall_lab:
        was0 = colc_at_hall
        was1 = colc_at_lab
        colc_at_hall = False
        colc_at_lab = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_hall = was0
        colc_at_lab = was1
        if found:
            colc_next = 1
            return True
    if colc_at_kitchen and colc_path_kitchen_hall:
        was0 = colc_at_hall
        was1 = colc_at_kitchen
        colc_at_kitchen = False
        colc_at_hall = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_hall = was0
        colc_at_kitchen = was1
        if found:
            colc_next = 2
            return True
    if colc_at_kitchen and colc_path_kitchen_office:
        was0 = colc_at_kitchen
        was1 = colc_at_office
        colc_at_kitchen = False
        colc_at_office = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_kitchen = was0
        colc_at_office = was1
        if found:
            colc_next = 3
            return True
    if colc_at_office and colc_path_office_kitchen:
        was0 = colc_at_kitchen
        was1 = colc_at_office
        colc_at_office = False
        colc_at_kitchen = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_kitchen = was0
        colc_at_office = was1
        if found:
            colc_next = 4
            return True
    if colc_at_office and colc_path_office_lab:
        was0 = colc_at_lab
        was1 = colc_at_office
        colc_at_office = False
        colc_at_lab = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_lab = was0
        colc_at_office = was1
        if found:
            colc_next = 5
            return True
    if colc_at_lab and colc_path_lab_hall:
        was0 = colc_at_hall
        was1 = colc_at_lab
        colc_at_lab = False
        colc_at_hall = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_hall = was0
        colc_at_lab = was1
        if found:
            colc_next = 6
            return True
    if colc_at_lab and colc_path_lab_office:
        was0 = colc_at_lab
        was1 = colc_at_office
        colc_at_lab = False
        colc_at_office = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_at_lab = was0
        colc_at_office = was1
        if found:
            colc_next = 7
            return True
    if colc_at_hall and colc_free and colc_placed_cup_hall:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_hall
        colc_free = False
        colc_placed_cup_hall = False
        colc_carrying_cup = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_hall = was2
        if found:
            colc_next = 8
            return True
    if colc_at_kitchen and colc_free and colc_placed_cup_kitchen:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_kitchen
        colc_free = False
        colc_placed_cup_kitchen = False
        colc_carrying_cup = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_kitchen = was2
        if found:
            colc_next = 9
            return True
    if colc_at_office and colc_free and colc_placed_cup_office:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_office
        colc_free = False
        colc_placed_cup_office = False
        colc_carrying_cup = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_office = was2
        if found:
            colc_next = 10
            return True
    if colc_at_lab and colc_free and colc_placed_cup_lab:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_lab
        colc_free = False
        colc_placed_cup_lab = False
        colc_carrying_cup = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_lab = was2
        if found:
            colc_next = 11
            return True
    if colc_at_hall and colc_free and colc_placed_book_hall:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_hall
        colc_free = False
        colc_placed_book_hall = False
        colc_carrying_book = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_hall = was2
        if found:
            colc_next = 12
            return True
    if colc_at_kitchen and colc_free and colc_placed_book_kitchen:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_kitchen
        colc_free = False
        colc_placed_book_kitchen = False
        colc_carrying_book = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_kitchen = was2
        if found:
            colc_next = 13
            return True
    if colc_at_office and colc_free and colc_placed_book_office:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_office
        colc_free = False
        colc_placed_book_office = False
        colc_carrying_book = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_office = was2
        if found:
            colc_next = 14
            return True
    if colc_at_lab and colc_free and colc_placed_book_lab:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_lab
        colc_free = False
        colc_placed_book_lab = False
        colc_carrying_book = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_lab = was2
        if found:
            colc_next = 15
            return True
    if colc_at_hall and colc_carrying_cup:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_hall
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_hall = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_hall = was2
        if found:
            colc_next = 16
            return True
    if colc_at_kitchen and colc_carrying_cup:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_kitchen
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_kitchen = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_kitchen = was2
        if found:
            colc_next = 17
            return True
    if colc_at_office and colc_carrying_cup:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_office
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_office = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_office = was2
        if found:
            colc_next = 18
            return True
    if colc_at_lab and colc_carrying_cup:
        was0 = colc_carrying_cup
        was1 = colc_free
        was2 = colc_placed_cup_lab
        colc_carrying_cup = False
        colc_free = True
        colc_placed_cup_lab = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_cup = was0
        colc_free = was1
        colc_placed_cup_lab = was2
        if found:
            colc_next = 19
            return True
    if colc_at_hall and colc_carrying_book:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_hall
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_hall = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_hall = was2
        if found:
            colc_next = 20
            return True
    if colc_at_kitchen and colc_carrying_book:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_kitchen
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_kitchen = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_kitchen = was2
        if found:
            colc_next = 21
            return True
    if colc_at_office and colc_carrying_book:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_office
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_office = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_office = was2
        if found:
            colc_next = 22
            return True
    if colc_at_lab and colc_carrying_book:
        was0 = colc_carrying_book
        was1 = colc_free
        was2 = colc_placed_book_lab
        colc_carrying_book = False
        colc_free = True
        colc_placed_book_lab = True
        found = colc_search(goal, _wrap(depth - 1))
        colc_carrying_book = was0
        colc_free = was1
        colc_placed_book_lab = was2
        if found:
            colc_next = 23
            return True
    return False


def colc_reach(goal):
    global colc_budget
    failures = 0
    while not colc_goal(goal) and failures < 8:
        depth = 0
        found = False
        colc_budget = 20000
        while not found and depth < 10 and colc_budget > 0:
            depth += 1
            if depth > 0x7FFFFFFF:
                depth = -0x80000000
            found = colc_search(goal, depth)
        if not found:
            Log("colc: goal " + str(goal) + " cannot be reached from here")
            return
        if not colc_do(colc_next, "colc replan " + str(goal) + ": " + str(depth) + " step(s), next "):
            failures += 1
            if failures > 0x7FFFFFFF:
                failures = -0x80000000


def colc_achieve_1():
    global colc_at_hall, colc_at_kitchen, colc_at_office, colc_carrying_cup, colc_free
    global colc_path_hall_kitchen, colc_path_kitchen_office, colc_placed_cup_kitchen
    global colc_placed_cup_office
    on_plan = not colc_goal(1)
    if on_plan:
        Log("colc plan 1: GoTo(hall, kitchen), PickUp(cup, kitchen), GoTo(kitchen, office), PutDown(cup, office)")
    if on_plan:
        on_plan = colc_at_hall and colc_path_hall_kitchen
        if on_plan:
            on_plan = GoTo(0, 1)
            if on_plan:
                colc_at_hall = False
                colc_at_kitchen = True
            else:
                Log("colc failed: GoTo(hall, kitchen)")
                colc_path_hall_kitchen = False
    if on_plan:
        on_plan = colc_at_kitchen and colc_free and colc_placed_cup_kitchen
        if on_plan:
            PickUp(4, 1)
            colc_free = False
            colc_placed_cup_kitchen = False
            colc_carrying_cup = True
            on_plan = True
    if on_plan:
        on_plan = colc_at_kitchen and colc_path_kitchen_office
        if on_plan:
            on_plan = GoTo(1, 2)
            if on_plan:
                colc_at_kitchen = False
                colc_at_office = True
            else:
                Log("colc failed: GoTo(kitchen, office)")
                colc_path_kitchen_office = False
    if on_plan:
        on_plan = colc_at_office and colc_carrying_cup
        if on_plan:
            PutDown(4, 2)
            colc_carrying_cup = False
            colc_free = True
            colc_placed_cup_office = True
            on_plan = True
    colc_reach(1)


def colc_achieve_2():
    global colc_at_hall, colc_at_kitchen, colc_at_lab, colc_at_office, colc_carrying_book, colc_free
    global colc_path_hall_kitchen, colc_path_kitchen_hall, colc_path_lab_hall, colc_path_office_lab
    global colc_placed_book_kitchen, colc_placed_book_lab
    on_plan = not colc_goal(2)
    if on_plan:
        Log("colc plan 2: GoTo(office, lab), PickUp(book, lab), GoTo(lab, hall), GoTo(hall, kitchen),")
        Log("colc plan 2 continued: PutDown(book, kitchen), GoTo(kitchen, hall)")
    if on_plan:
        on_plan = colc_at_office and colc_path_office_lab
        if on_plan:
            on_plan = GoTo(2, 3)
            if on_plan:
                colc_at_office = False
                colc_at_lab = True
            else:
                Log("colc failed: GoTo(office, lab)")
                colc_path_office_lab = False
    if on_plan:
        on_plan = colc_at_lab and colc_free and colc_placed_book_lab
        if on_plan:
            PickUp(5, 3)
            colc_free = False
            colc_placed_book_lab = False
            colc_carrying_book = True
            on_plan = True
    if on_plan:
        on_plan = colc_at_lab and colc_path_lab_hall
        if on_plan:
            on_plan = GoTo(3, 0)
            if on_plan:
                colc_at_lab = False
                colc_at_hall = True
            else:
                Log("colc failed: GoTo(lab, hall)")
                colc_path_lab_hall = False
    if on_plan:
        on_plan = colc_at_hall and colc_path_hall_kitchen
        if on_plan:
            on_plan = GoTo(0, 1)
            if on_plan:
                colc_at_hall = False
                colc_at_kitchen = True
            else:
                Log("colc failed: GoTo(hall, kitchen)")
                colc_path_hall_kitchen = False
    if on_plan:
        on_plan = colc_at_kitchen and colc_carrying_book
        if on_plan:
            PutDown(5, 1)
            colc_carrying_book = False
            colc_free = True
            colc_placed_book_kitchen = True
            on_plan = True
    if on_plan:
        on_plan = colc_at_kitchen and colc_path_kitchen_hall
        if on_plan:
            on_plan = GoTo(1, 0)
            if on_plan:
                colc_at_kitchen = False
                colc_at_hall = True
            else:
                Log("colc failed: GoTo(kitchen, hall)")
                colc_path_kitchen_hall = False
    colc_reach(2)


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
