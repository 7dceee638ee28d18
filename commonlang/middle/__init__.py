"""The middle: the target-neutral IR and the lowering from a checked script and one
robot to it, with the IR passes a target's [semantics] ask for."""
