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
    colc_achieve(1)
    colc_achieve(2)


# Goals (docs/language.md §14): what the robot believes of the world's facts that
# change, one bit each of an int; per action the masks of its preconditions and
# effects; the compile-time plans and what the rest of each needs; the search for
# a detour when a plan fails (commonlang/backends/cpp/goal_runtime.py says how)
# the facts that change, by number:
# 0 at(hall), 1 at(kitchen), 2 at(lab), 3 at(office), 4 carrying(book), 5 carrying(cup),
# 6 free(), 7 path(hall, kitchen), 8 path(hall, lab), 9 path(kitchen, hall),
# 10 path(kitchen, office), 11 path(lab, hall), 12 path(lab, office),
# 13 path(office, kitchen), 14 path(office, lab), 15 placed(book, hall),
# 16 placed(book, kitchen), 17 placed(book, lab), 18 placed(book, office),
# 19 placed(cup, hall), 20 placed(cup, kitchen), 21 placed(cup, lab),
# 22 placed(cup, office)


def _colc_now():
    # seconds, from the platform's clock: time.monotonic() (CPython, and
    # the simulator's virtual clock), else MicroPython's utime.ticks_ms();
    # looked up when called, where no script name can shadow them
    try:
        return __import__("time").monotonic()
    except (ImportError, AttributeError):
        return __import__("utime").ticks_ms() / 1000.0


_COLC_DEPTH = 6
_COLC_PLAN_MAX = 12
_COLC_NODES = 1152
_COLC_FAILURES = 8
_COLC_LEARNT = 8
_colc_pre = (
    0x81, 0x101, 0x202, 0x402, 0x804, 0x1004,
    0x20044, 0x14, 0x2008, 0x4008, 0x400048, 0x11,
    0x12, 0x18, 0x21, 0x22, 0x28, 0x24,
    0x8041, 0x10042, 0x40048, 0x80041, 0x100042, 0x200044,
)
_colc_add = (
    0x2, 0x4, 0x1, 0x8, 0x1, 0x8,
    0x10, 0x20040, 0x2, 0x4, 0x20, 0x8040,
    0x10040, 0x40040, 0x80040, 0x100040, 0x400040, 0x200040,
    0x10, 0x10, 0x10, 0x20, 0x20, 0x20,
)
_colc_del = (
    0x1, 0x1, 0x2, 0x2, 0x4, 0x4,
    0x20040, 0x10, 0x8, 0x8, 0x400040, 0x10,
    0x10, 0x10, 0x20, 0x20, 0x20, 0x20,
    0x8040, 0x10040, 0x40040, 0x80040, 0x100040, 0x200040,
)
_colc_fail_add = (
    0x0, 0x0, 0x0, 0x0, 0x0, 0x0,
    0x0, 0x0, 0x0, 0x0, 0x0, 0x0,
    0x0, 0x0, 0x0, 0x0, 0x0, 0x0,
    0x0, 0x0, 0x0, 0x0, 0x0, 0x0,
)
_colc_fail_del = (
    0x80, 0x100, 0x200, 0x400, 0x800, 0x1000,
    0x0, 0x0, 0x2000, 0x4000, 0x0, 0x0,
    0x0, 0x0, 0x0, 0x0, 0x0, 0x0,
    0x0, 0x0, 0x0, 0x0, 0x0, 0x0,
)
_colc_fail_facts = (
    (7,), (8,), (9,), (10,), (11,), (12,), (), (),
    (13,), (14,), (), (), (), (), (), (),
    (), (), (), (), (), (), (), (),
)
_colc_call = (
    (0, 0, 1),  # GoTo(hall, kitchen)
    (0, 0, 3),  # GoTo(hall, lab)
    (0, 1, 0),  # GoTo(kitchen, hall)
    (0, 1, 2),  # GoTo(kitchen, office)
    (0, 3, 0),  # GoTo(lab, hall)
    (0, 3, 2),  # GoTo(lab, office)
    (1, 5, 3),  # PickUp(book, lab)
    (2, 5, 3),  # PutDown(book, lab)
    (0, 2, 1),  # GoTo(office, kitchen)
    (0, 2, 3),  # GoTo(office, lab)
    (1, 4, 2),  # PickUp(cup, office)
    (2, 5, 0),  # PutDown(book, hall)
    (2, 5, 1),  # PutDown(book, kitchen)
    (2, 5, 2),  # PutDown(book, office)
    (2, 4, 0),  # PutDown(cup, hall)
    (2, 4, 1),  # PutDown(cup, kitchen)
    (2, 4, 2),  # PutDown(cup, office)
    (2, 4, 3),  # PutDown(cup, lab)
    (1, 5, 0),  # PickUp(book, hall)
    (1, 5, 1),  # PickUp(book, kitchen)
    (1, 5, 2),  # PickUp(book, office)
    (1, 4, 0),  # PickUp(cup, hall)
    (1, 4, 1),  # PickUp(cup, kitchen)
    (1, 4, 3),  # PickUp(cup, lab)
)
_colc_arity = (
    2, 2, 2,
)
_colc_forget_ms = (
    20000, 0, 0,
)
_colc_plans = (
    (0, 22, 3, 16), (9, 6, 4, 0, 12, 2),
)
_colc_needs = (
    (0x1004c1, 0x100442, 0x422, 0x28, 0x400000,), (0x24ac8, 0x20ac4, 0xa94, 0x291, 0x212, 0x10202, 0x10001,),
)
_colc_names = (
    'hall', 'kitchen', 'office', 'lab', 'cup', 'book',
)
_colc_metamethods = (
    'GoTo', 'PickUp', 'PutDown',
)
_colc_belief = 0x127fc1
# what failures taught: [fact, held before, forgotten at (s), action]
_colc_learnt = []
# the detour being run: its actions, where in it, the plan position after
_colc_detour = [[], 0, -1]
# the compile-time plan's next step otherwise
_colc_next = [0]


def _colc_rejoin(state, goal):
    # the largest j whose need holds in state (len(plan): the goal holds), or -1
    best = -1
    j = 0
    for need in _colc_needs[goal]:
        if state & need == need:
            best = j
        j += 1
    return best


def _colc_detour_holds(goal):
    # whether the rest of the detour can run from the belief and leads onto the plan
    state = _colc_belief
    actions, at, rejoin = _colc_detour
    for action in actions[at:]:
        pre = _colc_pre[action]
        if state & pre != pre:
            return False
        state = (state & ~_colc_del[action]) | _colc_add[action]
    need = _colc_needs[goal][rejoin]
    return state & need == need


def _colc_search(goal, start, deepest, budget):
    # iterative deepening from start to any need of the goal's plan, at most deepest
    # steps and budget nodes: (0, the shortest way, the plan position it leads to),
    # (1,) nothing, (2,) a limit
    j = _colc_rejoin(start, goal)
    if j >= 0:
        return (0, [], j)
    visited = 0
    count = len(_colc_pre)
    for limit in range(1, deepest + 1):
        cut = False
        levels = [start]
        tried = [0]
        path = []
        while levels:
            depth = len(levels) - 1
            state = levels[depth]
            action = tried[depth]
            while action < count and state & _colc_pre[action] != _colc_pre[action]:
                action += 1
            if action == count:
                levels.pop()
                tried.pop()
                if path:
                    path.pop()
                continue
            tried[depth] = action + 1
            child = (state & ~_colc_del[action]) | _colc_add[action]
            if child in levels:
                continue
            visited += 1
            if visited > budget:
                return (2,)
            j = _colc_rejoin(child, goal)
            if j >= 0:
                return (0, path + [action], j)
            if depth + 1 < limit:
                levels.append(child)
                tried.append(0)
                path.append(action)
            else:
                cut = True
        if not cut:
            return (1,)
    return (2,)


def _colc_runnable(goal):
    # the steps of the plan being run that can still run, and the state they lead to
    state = _colc_belief
    kept = []
    actions, at, rejoin = _colc_detour
    plan = _colc_plans[goal]
    rest = plan[_colc_next[0]:]
    if at < len(actions):
        rest = actions[at:] + list(plan[rejoin:])
    for action in rest:
        pre = _colc_pre[action]
        if len(kept) >= _COLC_PLAN_MAX or state & pre != pre:
            break
        state = (state & ~_colc_del[action]) | _colc_add[action]
        kept.append(action)
    return state, kept


def _colc_replan(goal):
    # the steps that can still run and a way from where they lead back onto the
    # compile-time plan (a repair); or a way from where the robot is, if one is
    # shorter (looked for with an eighth of the nodes when there is a repair)
    steps = len(_colc_plans[goal])
    state, kept = _colc_runnable(goal)
    found = _colc_search(goal, state, min(_COLC_DEPTH, _COLC_PLAN_MAX - len(kept)), _COLC_NODES)
    length = 0xFFFF
    if found[0] == 0:
        found = (0, kept + found[1], found[2])
        length = len(found[1]) + steps - found[2]
    if kept:
        deepest = _COLC_DEPTH
        if found[0] == 0 and length - 1 < deepest:
            deepest = length - 1
        direct = _colc_search(goal, _colc_belief, deepest,
                              _COLC_NODES // 8 if found[0] == 0 else _COLC_NODES)
        if direct[0] == 0 and len(direct[1]) + steps - direct[2] < length:
            found = direct
        elif found[0] != 0:
            found = direct
    return found


def _colc_forget_expired():
    global _colc_belief
    now = _colc_now()
    for slot in list(_colc_learnt):
        if now >= slot[2]:
            if slot[1]:
                _colc_belief |= 1 << slot[0]
            else:
                _colc_belief &= ~(1 << slot[0])
            _colc_learnt.remove(slot)
            _colc_say_forgot(slot[3])


def _colc_learn(fact, action, forget_ms):
    # believed until forget_ms have passed, then as before: its own slot if it is
    # learnt again, else a free one, else the one due first
    until = _colc_now() + forget_ms / 1000.0
    for slot in _colc_learnt:
        if slot[0] == fact:
            slot[2] = until
            slot[3] = action
            return
    if len(_colc_learnt) >= _COLC_LEARNT:
        first = _colc_learnt[0]
        for slot in _colc_learnt:
            if slot[2] < first[2]:
                first = slot
        _colc_learnt.remove(first)
    _colc_learnt.append([fact, bool(_colc_belief >> fact & 1), until, action])


def _colc_run(action):
    # one step: the metamethod's call, then its effects or what its failure taught
    global _colc_belief
    if colc_act(*_colc_call[action]):
        _colc_belief = (_colc_belief & ~_colc_del[action]) | _colc_add[action]
        return True
    _colc_say_failed(action)
    forget_ms = _colc_forget_ms[_colc_call[action][0]]
    if forget_ms:
        for fact in _colc_fail_facts[action]:
            _colc_learn(fact, action, forget_ms)
    _colc_belief = (_colc_belief & ~_colc_fail_del[action]) | _colc_fail_add[action]
    return False


def _colc_observe(fact, holds):
    global _colc_belief
    if holds:
        _colc_belief |= 1 << fact
    else:
        _colc_belief &= ~(1 << fact)
    for slot in list(_colc_learnt):
        if slot[0] == fact:
            _colc_learnt.remove(slot)     # seen: no longer a guess to forget


def _colc_achieve(goal):
    # run goal (from 1) until it holds; False when it was given up
    goal -= 1
    plan = _colc_plans[goal]
    steps = len(plan)
    detour = _colc_detour
    detour[0], detour[1], detour[2] = [], 0, -1
    _colc_next[0] = 0
    if _colc_rejoin(_colc_belief, goal) < steps:
        _colc_say_plan(goal, plan)
    failures = 0
    while True:
        _colc_forget_expired()
        j = _colc_rejoin(_colc_belief, goal)
        if j == steps:
            return True
        if detour[1] < len(detour[0]) and j < detour[2] and _colc_detour_holds(goal):
            action = detour[0][detour[1]]
            detour[1] += 1
        elif j >= 0:
            detour[0], detour[1], detour[2] = [], 0, -1
            action = plan[j]
            _colc_next[0] = j + 1
        else:
            found = _colc_replan(goal)
            if found[0] != 0:
                _colc_say_given_up(goal, found[0])
                return False
            detour[0], detour[1], detour[2] = found[1], 1, found[2]
            _colc_say_replan(goal, len(found[1]) + steps - found[2], found[1][0])
            action = found[1][0]
        if not _colc_run(action):
            failures += 1
            if failures > _COLC_FAILURES:
                _colc_say_given_up(goal, 3)
                return False



def _colc_action_text(action):
    call = _colc_call[action]
    objects = call[1:1 + _colc_arity[call[0]]]
    return _colc_metamethods[call[0]] + "(" + ", ".join(_colc_names[n] for n in objects) + ")"


def _colc_say_plan(goal, plan):
    # about 90 characters a line, as the C++ back end's log
    line = "colc plan " + str(goal + 1) + ":"
    first = True
    for k, action in enumerate(plan):
        if not first and len(line) > 90:
            colc_say(line)
            line = "colc plan " + str(goal + 1) + " continued:"
            first = True
        line += " " + _colc_action_text(action) + ("," if k + 1 < len(plan) else "")
        first = False
    colc_say(line)


def _colc_say_failed(action):
    colc_say("colc failed: " + _colc_action_text(action))


def _colc_say_forgot(action):
    colc_say("colc forgets what the failure of " + _colc_action_text(action) + " taught")


def _colc_say_replan(goal, steps, next_action):
    colc_say("colc replan " + str(goal + 1) + ": " + str(steps) + " step(s), next " +
          _colc_action_text(next_action))


def _colc_say_given_up(goal, why):
    line = "colc: goal " + str(goal + 1)
    if why == 1:
        line += " cannot be reached from here"
    elif why == 2:
        line += (": search limit reached (" + str(_COLC_DEPTH) + " steps, " +
                 str(_COLC_NODES) + " nodes), given up")
    else:
        line += " given up after " + str(_COLC_FAILURES + 1) + " failures"
    colc_say(line)



def colc_achieve(goal):
    return _colc_achieve(goal)


def colc_observe(fact, holds):
    _colc_observe(fact, holds)


def colc_act(metamethod, a0, a1):
    if metamethod == 0:
        return GoTo(a0, a1)
    if metamethod == 1:
        PickUp(a0, a1)
        return True
    if metamethod == 2:
        PutDown(a0, a1)
        return True
    return False


def colc_say(text):
    Log(text)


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
