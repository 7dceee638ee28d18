"""docs/language.md#time on the real programs: a metamethod that takes a duration
(MoveForward, MoveBackward, TurnLeft/TurnRight by degrees * TURN_MS_PER_DEGREE,
Idle, Delay) lasts that long on every robot, within 2 ms, and a loop iteration adds
less than 1 ms to what its calls ask.

Each robot's programs run in the simulator (the Shield-Bot's firmware in simavr,
the EV3 program on python-ev3dev2 and the virtual clock) and every call is measured
two ways (timing_testing.py): from what the wheels did (servo pulse trains, motor
command writes) and from the time between consecutive metamethod calls (the trace
channel reports each call when it starts). The Shield-Bot's driveFor is also
compiled on the host against a clock that starts just before micros() wraps.

What a traced call costs is in the figures: on the Shield-Bot, reporting a call on
the trace channel (GPIOR0) takes 0.05 to 0.15 ms of the firmware's time (printing
its arguments), about 0.3 ms of a 92 ms loop of three calls; untraced the loop
adds about 0.05 ms (bench/timing.py shows both).
"""

from __future__ import annotations

import subprocess
import sys
from itertools import pairwise
from unittest import mock

import pytest
from colc_testing import FIXTURES
from timing_testing import (
    ROBOTS,
    TOLERANCE_MS,
    call_ms,
    call_steps,
    expected_phases,
    iteration_starts,
    phase_errors,
    wheel_commands,
    wheel_phases,
    write_script,
)

from commonlang.driver import compile_file
from commonlang.platforms.ev3dev import simulator as ev3
from commonlang.sim.simulator import simulate

DURATIONS = (1, 5, 19, 20, 21, 30, 49, 100, 630)
SIDES = ("left", "right")
EPSILON = 1e-6              # float sums of simulated milliseconds


def _durations_calls():
    """Every metamethod with a duration, each call between two calls that tell the
    wheels something else, so that the wheels change at its start and at its end
    (a Delay, which tells them nothing, after an Idle and before a drive)."""
    calls = []
    for name in ("MoveForward", "MoveBackward", "Idle"):
        separator = ("MoveForward", 40) if name == "Idle" else ("Idle", 40)
        for ms in DURATIONS:
            calls += [separator, (name, ms)]
        calls.append(separator)
    for ms in DURATIONS:
        calls += [("Idle", 40), ("Delay", ms), ("MoveForward", 40)]
    for name in ("TurnLeft", "TurnRight"):
        for degrees in (3, 7, 90):                 # 21, 49 and 630 ms
            calls += [("Idle", 40), (name, degrees)]
    return calls + [("Idle", 40)]


DURATIONS_CALLS = _durations_calls()
LOOP = (("MoveForward", 30), ("TurnLeft", 7), ("Idle", 13))      # 92 ms asked


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """runs(name, setup, loop, duration_ms) -> {robot: SimRun}, simulated once."""
    folder = tmp_path_factory.mktemp("timing")
    done = {}

    def get(name, setup=(), loop=(("Idle", 1000),), duration_ms=None):
        if name not in done:
            script = write_script(folder, setup, loop, name)
            if duration_ms is None:
                duration_ms = sum(call_ms(n, a) for n, a in setup) + 500
            done[name] = {r.robot.config: r for r in simulate(script, duration_ms=duration_ms)}
        return done[name]

    return get


def within(errors):
    """The (what, measured, asked) of `errors` more than TOLERANCE_MS off."""
    return [(what, round(got, 2), asked) for what, got, asked in errors
            if abs(got - asked) > TOLERANCE_MS]


# ----- each call lasts its time ---------------------------------------------------

@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("robot", ROBOTS)
def test_the_wheels_do_each_call_for_its_time(runs, robot, side):
    """Every phase of the wheel (a drive, an Idle, Idle + Delay + Idle) lasts what the
    calls ask, to 2 ms, read from the servo pulses or the motor command writes. A
    1 ms drive is no phase: the Shield-Bot sends no pulse for it (the test below),
    the EV3 runs its motors for less than a millisecond."""
    sim_run = runs("Durations", DURATIONS_CALLS)[robot]
    assert len(sim_run.calls) > len(DURATIONS_CALLS)
    expected = expected_phases(DURATIONS_CALLS, side)
    errors = phase_errors(wheel_phases(sim_run, side), expected)
    assert len(errors) == len(expected) - 1         # the last goes on into loop()
    assert within(errors) == []


@pytest.mark.parametrize("robot", ROBOTS)
def test_each_call_lasts_its_time_from_call_to_call(runs, robot):
    """From each call to the next: its duration, to 2 ms."""
    sim_run = runs("Durations", DURATIONS_CALLS)[robot]
    steps = call_steps(sim_run)[:len(DURATIONS_CALLS)]
    assert [c.label() for c, _, _ in steps] == [f"{n} {a}" for n, a in DURATIONS_CALLS]
    assert within((c.label(), step, asked) for c, step, asked in steps) == []


def test_a_shieldbot_drive_shorter_than_its_pulses_sends_none(runs):
    """A pulse pair takes as long as its longer pulse (1.7 ms): a drive shorter than
    that sends none rather than outlast its time, and leaves the wheels as they were
    (stopped, between two Idle(40)); their stop pulses keep coming every 20 ms."""
    sim_run = runs("Durations", DURATIONS_CALLS)["ShieldBot1"]
    calls = sim_run.calls
    for name in ("MoveForward", "MoveBackward"):
        at = next(i for i, c in enumerate(calls) if c.label() == f"{name} 1")
        before, after = calls[at - 1].t_ms, calls[at + 2].t_ms       # Idle(40) around it
        commands = [(t, c) for t, c in wheel_commands(sim_run, "left") if before <= t < after]
        assert {c for _, c in commands} == {0}, name               # stop pulses only
        frames = [b - a for (a, _), (b, _) in pairwise(commands)]
        assert len(frames) >= 3 and all(18 < ms < 22 for ms in frames), (name, frames)


# ----- a duration of 0 or less returns at once -------------------------------------

ZERO_CALLS = [("Idle", 40), ("MoveForward", 0), ("MoveForward", -5), ("MoveBackward", -100),
              ("TurnLeft", 0), ("TurnRight", -3), ("Idle", 0), ("Idle", -1), ("Delay", 0),
              ("Delay", -1), ("Idle", 40)]


@pytest.mark.parametrize("robot", ROBOTS)
def test_a_duration_of_0_or_less_moves_nothing(runs, robot):
    """The wheels stay stopped; Delay(-1) does not wait 49 days (delay() takes an
    unsigned long) and the EV3 does not sleep a negative time (a ValueError on the
    brick: test_negative_durations_never_sleep_on_an_ev3)."""
    sim_run = runs("Zero", ZERO_CALLS)[robot]
    assert len(sim_run.calls) > len(ZERO_CALLS)
    for side in SIDES:
        assert [c for _, _, c in wheel_phases(sim_run, side)] == [0]
    assert sim_run.calls[len(ZERO_CALLS) - 1].t_ms < 81 + 11 * 2


@pytest.mark.parametrize("robot", ROBOTS)
def test_a_duration_of_0_or_less_returns_at_once(runs, robot):
    steps = call_steps(runs("Zero", ZERO_CALLS)[robot])[1:len(ZERO_CALLS) - 1]
    assert [c.label() for c, _, _ in steps] == [f"{n} {a}" for n, a in ZERO_CALLS[1:-1]]
    assert within((c.label(), step, asked) for c, step, asked in steps) == []


def test_negative_durations_never_sleep_on_an_ev3(tmp_path):
    """time.sleep(-0.001) raises ValueError on the brick (the simulator's clock
    forgives it, the fake brick's does not)."""
    sys.path.insert(0, str(FIXTURES))
    from fake_ev3_sysfs import FakeBrick, load_program

    script = write_script(tmp_path, ZERO_CALLS, name="Zero")
    output = next(o for o in compile_file(script).outputs if o.target.name == "python_ev3")
    path = tmp_path / "Zero.py"
    path.write_text(output.text)
    brick = FakeBrick(tmp_path / "sys")
    with brick.installed():
        program = load_program(path, "colc_timing_zero")
        program.setup()
    assert brick.clock.now == pytest.approx(0.08)
    assert [w.value for w in brick.writes if w.attribute == "command"
            and w.value.startswith("run")] == []


# ----- what the EV3 spends on its motors -------------------------------------------

def test_an_ev3_whose_sysfs_is_ten_times_slower_keeps_its_times(tmp_path):
    """The EV3 drive sleeps only what is left of its time after tank().on() and
    before tank().off(): with every attribute access costing 1 ms instead of the
    simulator's 0.1 ms (on and off are 4 writes each), each call still lasts its
    time from call to call, to 2 ms (the trace's own line costs 1 ms too). Once it
    knows what they take, a drive too short to start and stop the motors in (5 ms
    here) only waits."""
    calls = [("Idle", 40), ("MoveForward", 30), ("Idle", 40), ("MoveForward", 5),
             ("TurnLeft", 7), ("MoveBackward", 100), ("TurnRight", 90), ("Idle", 13),
             ("Delay", 20), ("MoveForward", 630), ("Idle", 40)]
    script = write_script(tmp_path, calls, name="SlowBrick")
    real_run = subprocess.run
    slow = ["-c", "import commonlang.platforms.ev3dev.runner as r; r.ACCESS_COST_MS = 1.0; r.main()"]

    def slow_runner(argv, **kwargs):
        if argv[1:] == ["-m", "commonlang.platforms.ev3dev.runner"]:
            argv = [argv[0], *slow]
        return real_run(argv, **kwargs)

    with mock.patch.object(ev3.subprocess, "run", slow_runner):
        (sim_run,) = simulate(script, only="EV3_1",
                              duration_ms=sum(call_ms(n, a) for n, a in calls) + 200)
    steps = call_steps(sim_run)[:len(calls)]
    assert [c.label() for c, _, _ in steps] == [f"{n} {a}" for n, a in calls]
    assert within((c.label(), step, asked) for c, step, asked in steps) == []
    # MoveForward(5) only waited: no motor command from its call to the next
    (start, _, _), (end, _, _) = [(c.t_ms, s, a) for c, s, a in steps[3:5]]
    assert [e.line() for e in sim_run.events if e.source == "motor" and start <= e.t_ms < end
            and e.detail.startswith("command")] == []


# ----- a loop iteration adds under 1 ms --------------------------------------------

@pytest.mark.parametrize("robot", ROBOTS)
def test_a_loop_iteration_adds_under_1_ms(runs, robot):
    """loop() { MoveForward(30); TurnLeft(7); Idle(13); } for 10 s: each iteration
    92 ms and under 1 ms more from call to call; on the wheels, each within 2 ms and
    under 1 ms more on average."""
    sim_run = runs("Loop", (), LOOP, duration_ms=10_000)[robot]
    asked = sum(call_ms(n, a) for n, a in LOOP)
    starts = iteration_starts(sim_run, "MoveForward 30")
    assert len(starts) >= 100
    iterations = [b - a for a, b in pairwise(starts)]
    assert all(asked - EPSILON <= ms < asked + 1 for ms in iterations), (min(iterations),
                                                                         max(iterations))
    assert all(step < asked_ms + 1 for _, step, asked_ms in call_steps(sim_run))
    forward = [start for start, _, command in wheel_phases(sim_run, "left") if command == 1]
    periods = [b - a for a, b in pairwise(forward)]
    assert len(periods) >= len(iterations) - 1
    # (the EV3's first drive starts its motors later into its call: it opens them)
    assert all(abs(ms - asked) <= TOLERANCE_MS for ms in periods), (min(periods), max(periods))
    assert abs(sum(periods) / len(periods) - asked) < 1


@pytest.mark.parametrize("robot", ROBOTS)
def test_a_loop_of_short_drives_keeps_its_time_and_the_servo_frame(runs, robot):
    """loop() { MoveForward(5); } for 2 s: each call 5 ms and under 1 ms more; the
    Shield-Bot still pulses its servos every 20 ms (a servo's frame), not every call
    (a pulse due when a call has no time left for it goes out at the start of the
    next, and the one after keeps to the 20 ms grid)."""
    sim_run = runs("ShortLoop", (), (("MoveForward", 5),), duration_ms=2_000)[robot]
    starts = iteration_starts(sim_run, "MoveForward 5")
    assert len(starts) >= 300
    iterations = [b - a for a, b in pairwise(starts)]
    assert all(5 - EPSILON <= ms < 6 for ms in iterations), (min(iterations), max(iterations))
    if robot == "ShieldBot1":
        pulses = [t for t, _ in wheel_commands(sim_run, "left")]
        frames = [b - a for a, b in pairwise(pulses)]
        assert len(pulses) == pytest.approx(2000 / 20, abs=2)
        assert all(18 < ms < 22 for ms in frames), (min(frames), max(frames))


# ----- driveFor across micros()'s wrap, on the host ---------------------------------

CLOCK_H = r"""
// A stand-in for the Arduino core: a clock that moves only when the sketch reads it
// (MICROS_COST_US a micros() call) or waits, and starts at START_US (the board's
// micros() and millis() are that clock, each wrapping at 2^32 of its unit).
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#define HIGH 1
#define LOW 0
#define INPUT 0
#define OUTPUT 1
#define INPUT_PULLUP 2
typedef bool boolean;
extern uint64_t clockUs;
uint32_t micros();
uint32_t millis();
void delay(unsigned long ms);
void delayMicroseconds(unsigned int us);
void yield();
void pinMode(uint8_t pin, uint8_t mode);
void digitalWrite(uint8_t pin, uint8_t level);
int digitalRead(uint8_t pin);
// The Uno's Timer1 as the Shield-Bot's setup() sets it for driveFor: TCNT1 counts
// ticks of 64 cycles (4 us at 16 MHz) of the same clock, from the value last
// written to it up to ICR1 and round again from 0; TIFR1's TOV1 is set each time it
// goes round, until a 1 is written to it. Reading TCNT1 or TIFR1 costs 1 us (16
// cycles: more than the AVR's 2, but the clock must move while the sketch waits on
// a flag).
#define F_CPU 16000000L
#define _BV(bit) (1 << (bit))
#define TOV1 0
#define CS10 0
#define CS11 1
#define WGM11 1
#define WGM12 3
#define WGM13 4
extern uint8_t TCCR1A, TCCR1B;
extern uint16_t OCR1A, OCR1B, ICR1;
struct Timer1Count {
    operator uint16_t();
    Timer1Count &operator=(uint16_t value);
};
struct Timer1Flags {
    operator uint8_t();
    Timer1Flags &operator=(uint8_t ones);
};
extern Timer1Count TCNT1;
extern Timer1Flags TIFR1;
"""

CLOCK_MAIN = r"""
#include <string.h>
#include "Arduino.h"
uint64_t clockUs;                 // since START_US
static uint64_t costUs, startUs;
static bool logPins;
static unsigned long rises[256];
uint32_t micros() { clockUs += costUs; return (uint32_t)(startUs + clockUs); }
uint32_t millis() { return (uint32_t)((startUs + clockUs) / 1000); }
void delay(unsigned long ms) { clockUs += (uint64_t)ms * 1000; }
void delayMicroseconds(unsigned int us) { clockUs += us; }
void yield() {}
void pinMode(uint8_t, uint8_t) {}
int digitalRead(uint8_t) { return HIGH; }
void digitalWrite(uint8_t pin, uint8_t level) {
    if (level) rises[pin]++;
    if (logPins) printf("P %llu %u %u\n", (unsigned long long)clockUs, pin, level);
}
uint8_t TCCR1A, TCCR1B;
uint16_t OCR1A, OCR1B, ICR1;
Timer1Count TCNT1;
Timer1Flags TIFR1;
static uint64_t timer1Zero;     // the tick at which TCNT1 last was (or would have been) 0
static uint64_t timer1Rounds;   // the times it went round since then, as far as TIFR1 knows
static bool timer1Overflow;
static uint64_t ticks() { return (startUs + clockUs) / 4; }
static void timer1Update() {
    uint64_t rounds = (ticks() - timer1Zero) / ((uint64_t)ICR1 + 1);
    if (rounds != timer1Rounds) timer1Overflow = true;
    timer1Rounds = rounds;
}
Timer1Count::operator uint16_t() {
    clockUs += 1;
    timer1Update();
    return (uint16_t)((ticks() - timer1Zero) % ((uint64_t)ICR1 + 1));
}
Timer1Count &Timer1Count::operator=(uint16_t value) {
    timer1Update();
    timer1Zero = ticks() - value;
    timer1Rounds = 0;
    return *this;
}
Timer1Flags::operator uint8_t() {
    clockUs += 1;
    timer1Update();
    return timer1Overflow ? _BV(TOV1) : 0;
}
Timer1Flags &Timer1Flags::operator=(uint8_t ones) {
    timer1Update();
    if (ones & _BV(TOV1)) timer1Overflow = false;
    return *this;
}
void MoveForward(int32_t time);
void Idle(int32_t time);
void Delay(int32_t time);
void setup();
// argv: MICROS_COST_US START_US LOG(0/1) then NAME ARGUMENT ...; runs the sketch's
// setup() (the robot's own: pins, Timer1) and the calls, printing each call's start
// and end on the clock, and how many pulses each pin got
int main(int argc, char **argv) {
    costUs = strtoull(argv[1], 0, 10);
    startUs = strtoull(argv[2], 0, 10);
    logPins = argv[3][0] == '1';
    setup();
    for (int i = 4; i + 1 < argc; i += 2) {
        long argument = strtol(argv[i + 1], 0, 10);
        uint64_t before = clockUs;
        if (!strcmp(argv[i], "MoveForward")) MoveForward(argument);
        else if (!strcmp(argv[i], "Idle")) Idle(argument);
        else Delay(argument);
        printf("C %s %ld %llu %llu\n", argv[i], argument, (unsigned long long)before,
               (unsigned long long)clockUs);
    }
    for (int pin = 0; pin < 256; pin++)
        if (rises[pin]) printf("R %d %lu\n", pin, rises[pin]);
    return 0;
}
"""

WRAP_US = 1 << 32


@pytest.fixture(scope="module", params=["ShieldBot1", "ShieldBotWiFi1"])
def host_drive(request, tmp_path_factory):
    """run(cost_us, start_us, calls, log) -> (calls [(name, arg, start, end)], pin
    events [(t_us, pin, level)], rises {pin: count}) of the robot's driveFor."""
    folder = tmp_path_factory.mktemp(f"wrap-{request.param}")
    kind = "ArduinoShieldBot" if request.param == "ShieldBot1" else "ESP8266ShieldBot"
    script = folder / "Wrap.commonlang"
    script.write_text(
        f"script Wrap targets ({kind}, {request.param}) {{\n"
        "    void loop() { MoveForward(1); Idle(1); Delay(1); }\n}\n"
        "metamethodscollection {\n    meta void MoveForward(int time);\n"
        "    meta void Idle(int time);\n    meta void Delay(int time);\n}\n")
    (output,) = compile_file(script).outputs
    (folder / "Arduino.h").write_text(CLOCK_H)
    (folder / "sketch.cpp").write_text(output.text)
    (folder / "main.cpp").write_text(CLOCK_MAIN)
    exe = folder / "wrap"
    subprocess.run(["g++", "-std=gnu++17", "-O2", "-w", f"-I{folder}", str(folder / "sketch.cpp"),
                    str(folder / "main.cpp"), "-o", str(exe)], check=True, timeout=120)
    pins = {"ShieldBot1": (13, 12), "ShieldBotWiFi1": (14, 12)}[request.param]

    def run(cost_us, start_us, calls, log=True):
        argv = [str(exe), str(cost_us), str(start_us), "1" if log else "0"]
        for name, argument in calls:
            argv += [name, str(argument)]
        lines = subprocess.run(argv, capture_output=True, text=True, check=True,
                               timeout=120).stdout.splitlines()
        done = [(p[1], int(p[2]), int(p[3]), int(p[4])) for p in map(str.split, lines)
                if p[0] == "C"]
        events = [(int(p[1]), int(p[2]), int(p[3])) for p in map(str.split, lines)
                  if p[0] == "P"]
        rises = {int(p[1]): int(p[2]) for p in map(str.split, lines) if p[0] == "R"}
        return done, events, rises

    run.pins = pins
    return run


def test_drive_times_hold_across_the_micros_wrap(host_drive):
    """Starting 5 ms before micros() wraps: each call lasts its time to 10 us, the
    pulses of a drive are 20 ms apart, and a duration of 0 or less takes nothing."""
    calls = [("MoveForward", 30), ("Idle", 13), ("MoveForward", 1), ("Delay", 7),
             ("MoveForward", 0), ("MoveForward", -5), ("Idle", -1), ("Delay", -1),
             ("MoveForward", 49)]
    done, events, _ = host_drive(4, WRAP_US - 5000, calls)
    for (name, argument, start, end), call in zip(done, calls):
        assert end - start == pytest.approx(call_ms(*call) * 1000, abs=10), (name, argument)
    left = host_drive.pins[0]
    rises = [t for t, pin, level in events if pin == left and level]
    start = done[0][2]
    # MoveForward(30): 0, 20; Idle(13): 30; MoveForward(1): none; Delay(7) and the
    # calls of no time: none; MoveForward(49): 51, 71, 91
    assert [round((t - start) / 1000.0) for t in rises] == [0, 20, 30, 51, 71, 91]


def test_a_drive_longer_than_the_micros_wrap_keeps_its_time(host_drive):
    """MoveForward for 75 minutes (micros() wraps after 71.6): it lasts 75 minutes,
    to a tenth of a millisecond (the stand-in's micros() costs 50 us), with a pulse
    pair every 20 ms."""
    minutes_75 = 75 * 60 * 1000
    done, _, rises = host_drive(50, 12345, [("MoveForward", minutes_75)], log=False)
    (_, _, start, end), = done
    assert end - start == pytest.approx(minutes_75 * 1000, abs=100)
    for pin in host_drive.pins:
        assert rises[pin] == pytest.approx(minutes_75 / 20, abs=2)


def test_a_pulse_a_whole_micros_wrap_old_is_not_taken_for_a_new_one(host_drive):
    """A drive after a Delay of almost 2^32 us: micros() - (the last pulse) is then
    under 20 ms again, but the drive knows the pulse is old (on the Uno Timer1 has
    overflowed since, on the ESP8266 millis() says it is 71 minutes old), so it
    pulses at once instead of waiting for the frame it thinks is running."""
    calls = [("MoveForward", 30), ("Delay", 4294967), ("MoveForward", 30)]
    done, events, _ = host_drive(4, 0, calls)
    left = host_drive.pins[0]
    rises = [t for t, pin, level in events if pin == left and level]
    second = done[2][2]
    after = [t - second for t in rises if t >= second]
    assert after[0] < 100 and len(after) == 2
