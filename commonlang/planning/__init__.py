"""Goals and tasks: `achieve` planned at compile time, replanned on the robot.

    world block + robot kinds' <world>/<action>  --domain-->  grounded domain
    grounded domain + goal  --pddl--> PDDL text --solve (pyperplan)--> plan
    plan --validate (our own simulation of the effects)--> checked plan
    checked plans + grounded domain --goal_tables--> tables (facts as bit numbers,
    actions' preconditions and effects, plans and their regressions)
    tables --onboard/expand--> the tree: `achieve`/`observe` become calls of goal
    members; lowering hands the tables to the back end (ir.GoalRuntime), which
    writes the robot's monitoring and search in its own language
    (backends/cpp/goal_runtime.py, backends/python/goal_runtime.py)

A team (team.py, teamscript.py) is planned once for all its robots and split into
one program per robot (teamprogram.py, the protocol of handover.py, checked by SPIN
through promela.py); a robot's steps it can repair on its own (teamrepair.py) become
goals of the same on-board runtime, with tables of its private actions.

The expansion runs in the front end before the checks, so the calls it adds and
the small members through which the back end reaches the action metamethods are
checked, lowered and traced like any user code, for every target.
"""
