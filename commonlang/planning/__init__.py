"""Goals and tasks: `achieve` statements planned at compile time, replanned on the robot.

    world block + robot kinds' <world>/<action>  --domain-->  grounded domain
    grounded domain + goal  --pddl--> PDDL text --solve (pyperplan)--> plan
    plan --validate (our own simulation of the effects)--> checked plan
    checked plans + grounded domain --onboard--> CommonLang members (the plan as
    ordinary metamethod calls, a bounded search for replanning) --expand--> tree

The expansion runs in the front end before the checks, so what it adds is checked,
lowered and generated like any user method, for every target.
"""
