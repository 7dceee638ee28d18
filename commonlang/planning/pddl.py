"""PDDL text of a script's domain and of one goal's problem (`colc plan` prints it;
any PDDL planner can read it).

Costs are written with the :action-costs requirement, as planners of the IPC (Fast
Downward) read them; the copy given to pyperplan, which plans STRIPS with unit
costs and refuses :functions, leaves them out (commonlang/planning/engines.py).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from commonlang.frontend.syntax import GroundFact
    from commonlang.planning.domain import Domain, World


def _name(text: str) -> str:
    return text.lower()


def _atom(name, args, variables=False) -> str:
    parts = [_name(name)] + [("?" if variables else "") + _name(a) for a in args]
    return "(" + " ".join(parts) + ")"


def has_costs(domain: Domain) -> bool:
    """Whether any action costs other than 1 (else the PDDL is written without costs)."""
    return any(a.cost != 1 for _, a in domain.actions.values())


def domain_text(domain: Domain, name: str = "colc", costs: bool = True) -> str:
    """The PDDL domain: types, one predicate per fact, one action per metamethod."""
    costs = costs and has_costs(domain)
    types = sorted({t for f in domain.facts.values() for t in f.types} |
                   {t for impl, _ in domain.actions.values() for t in impl.objects.values()})
    requirements = ":strips :typing" + (" :action-costs" if costs else "")
    out = [f"(define (domain {_name(name)})", f"  (:requirements {requirements})",
           f"  (:types {' '.join(_name(t) for t in types)} - object)", "  (:predicates"]
    for fact in domain.facts.values():
        params = " ".join(f"?{chr(97 + i)} - {_name(t)}" for i, t in enumerate(fact.types))
        out.append(f"    ({_name(fact.name)}{' ' + params if params else ''})")
    out[-1] += ")"
    if costs:
        out.append("  (:functions (total-cost) - number)")
    for metamethod in sorted(domain.actions):
        impl, action = domain.actions[metamethod]
        params = " ".join(f"?{_name(impl.params[i][1])} - {_name(t)}"
                          for i, t in sorted(impl.objects.items()))
        out.append(f"  (:action {_name(metamethod)}")
        out.append(f"    :parameters ({params})")
        pre = [_atom(u.name, u.params, True) for u in action.pre]
        out.append(f"    :precondition (and {' '.join(pre)})")
        effects = [f"(not {_atom(u.name, u.params, True)})" for u in action.delete]
        effects += [_atom(u.name, u.params, True) for u in action.add]
        if costs:
            effects.append(f"(increase (total-cost) {action.cost})")
        out.append(f"    :effect (and {' '.join(effects)}))")
    out.append(")")
    return "\n".join(out) + "\n"


def problem_text(domain: Domain, world: World, state: Iterable[GroundFact],
                 goal: Iterable[GroundFact], name: str = "goal", domain_name: str = "colc",
                 costs: bool = True) -> str:
    """The PDDL problem of reaching `goal` (GroundFacts) from `state`."""
    costs = costs and has_costs(domain)
    out = [f"(define (problem {_name(name)}) (:domain {_name(domain_name)})", "  (:objects"]
    by_type: dict[str, list[str]] = {}
    for obj, kind in world.objects.items():
        by_type.setdefault(kind, []).append(obj)
    for kind, names in by_type.items():
        out.append(f"    {' '.join(_name(n) for n in names)} - {_name(kind)}")
    out[-1] += ")"
    init = [_atom(n, a) for n, a in sorted(state)]
    if costs:
        init.append("(= (total-cost) 0)")
    out.append("  (:init")
    out.extend(f"    {atom}" for atom in init)
    out[-1] += ")"
    out.append(f"  (:goal (and {' '.join(_atom(n, a) for n, a in sorted(goal))}))")
    if costs:
        out.append("  (:metric minimize (total-cost))")
    out.append(")")
    return "\n".join(out) + "\n"
