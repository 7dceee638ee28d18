"""What the simulator tests share: where the scenarios are, which scenario each
example is checked under, and `drive_phases`, which reads what the wheels did
straight from the actuator trace (servo pulse widths on the Shield-Bot's pins,
motor attribute writes on the EV3). A module of its own, not conftest.py: test
modules import it by name, and every test folder has a conftest.
"""

from __future__ import annotations

from pathlib import Path

from colc_testing import ROOT

HERE = Path(__file__).resolve().parent
SIM_FIXTURES = HERE / "fixtures"
SCENARIOS = ROOT / "examples" / "scenarios"

# Each example and the scenario its behaviour is checked under.
EXAMPLE_SCENARIOS = {
    "MyScript": "whisker.toml",
    "BumpCounter": "bumps.toml",
    "Patrol": "obstacle.toml",
    "Messages": "messages.toml",
    "Delivery": "delivery.toml",
    "Relay": "relay.toml",
}

def _pulses(events, pin_name):
    """[(start_ms, width_us)] of the HIGH pulses on one pin, from `pin` events."""
    pulses, rise = [], None
    for event in events:
        if event.source == "pin" and event.name == pin_name:
            if event.detail == "HIGH":
                rise = event.t_ms
            elif rise is not None:
                pulses.append((rise, (event.t_ms - rise) * 1000.0))
                rise = None
    return pulses


def _kind(left, right):
    """What two wheel commands (+ forward, - backward, 0 stop) make the robot do."""
    if left > 0 and right > 0:
        return "forward"
    if left < 0 and right < 0:
        return "backward"
    if left < 0 < right:
        return "left"
    if right < 0 < left:
        return "right"
    return "stop"


def _servo_frames(sim_run):
    """[(t_ms, left, right)] per 20 ms frame: +1/-1/0 from each servo pulse's width
    (the right servo is mirrored: a short pulse drives it forward)."""
    wheels = sim_run.robot.wheels
    left = _pulses(sim_run.events, f"D{wheels['left'].pin}")
    right = _pulses(sim_run.events, f"D{wheels['right'].pin}")

    def sign(width):
        return 1 if width > 1550 else -1 if width < 1450 else 0

    frames = []
    for (t, width_left), (_, width_right) in zip(left, right):
        frames.append((t, sign(width_left), -sign(width_right)))
    return frames


def _motor_commands(sim_run):
    """[(t_ms, left, right)] at every motor command: speed_sp sign while running."""
    port_side = {w.port: side for side, w in sim_run.robot.wheels.items()}
    speed_sp = {side: 0 for side in port_side.values()}
    running = {side: 0 for side in port_side.values()}
    states = []
    for event in sim_run.events:
        if event.source != "motor" or event.name not in port_side:
            continue
        side = port_side[event.name]
        attribute, _, value = event.detail.partition("=")
        if attribute == "speed_sp":
            speed_sp[side] = int(value)
        elif attribute == "command":
            running[side] = (speed_sp[side] > 0) - (speed_sp[side] < 0) \
                if value.startswith("run") else 0
            states.append((event.t_ms, running["left"], running["right"]))
    return states


def drive_phases(sim_run, gap_ms=25.0):
    """[(start_ms, end_ms, kind)]: what the robot's wheels did, merged into phases of
    forward / backward / left / right / stop; a stop shorter than `gap_ms` between two
    drives of one kind (the EV3 stops and restarts its motors between calls) is no
    phase of its own."""
    if sim_run.output.target.name == "arduino":
        frame = 20.0
        samples = []
        for t, left, right in _servo_frames(sim_run):
            if samples and t - samples[-1][0] > frame + 10:
                samples.append((samples[-1][0] + frame, "stop"))     # no pulses: stopped
            samples.append((t, _kind(left, right)))
    else:
        samples = [(t, _kind(left, right)) for t, left, right in _motor_commands(sim_run)]
        frame = 0.0
    phases = []
    for index, (t, kind) in enumerate(samples):
        end = samples[index + 1][0] if index + 1 < len(samples) else t + frame
        if phases and phases[-1][2] == kind:
            phases[-1][1] = end
        else:
            phases.append([t, end, kind])
    merged = []
    for phase in phases:
        if phase[2] == "stop" and phase[1] - phase[0] < gap_ms and merged:
            merged[-1][1] = phase[1]
            continue
        if merged and merged[-1][2] == phase[2]:
            merged[-1][1] = phase[1]
        else:
            merged.append(list(phase))
    # a motor started a moment before the other is not a phase
    return [(round(s, 1), round(e, 1), k) for s, e, k in merged if e - s >= 5.0]
