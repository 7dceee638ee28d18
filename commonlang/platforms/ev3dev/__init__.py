"""The ev3dev platform: LEGO EV3 bricks running ev3dev, programmed in Python.

    targets/python_ev3   the Python 3.5 target on python-ev3dev2 (target.toml, template)
    robots/              the EV3 kind and configuration (colc.robots)
    deployer.py          `ev3dev-ssh`: scp/ssh through the SDK's SshDeployer
    simulator.py         `ev3dev-sysfs`: the program on the real python-ev3dev2 over a
                         fake sysfs tree and a virtual clock, in runner.py's process
    fleet_member.py      that runner in a fleet's lockstep

Built on the plug-in SDK (commonlang.platform) only, as an outside platform is.
"""
