"""`colc doc`: a static HTML reference of the robot libraries, from a Catalog.

Pure, like a target's `generate`: `site(catalog)` returns {relative path: HTML} and
never touches the disk (cli/doc.py writes it through emit.write_files). The
pages are Jinja templates in doc_templates/ next to this file, rendered by
one Environment with HTML autoescaping on, so a native body's `<` or a doc's `&`
is text, never markup. Every page links to the others by relative file name and
carries the search index as embedded JSON, read by a small inline script: the
site works from file:// without a server.

    index.html                   libraries, kinds, configurations, the search box
    metamethods.html             which robot kind implements which metamethod
    kind-<Name>.html             metamethods (signature, doc, native body), parameters,
                                 settings
    configuration-<Name>.html    assigns (pins, ports, calibration), helpers
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

from jinja2 import Environment, FileSystemLoader, StrictUndefined

from commonlang import __version__
from commonlang.robots.model import Constant

if TYPE_CHECKING:
    from commonlang.robots.catalog import Catalog
    from commonlang.robots.model import RobotConfiguration

TEMPLATES = Path(__file__).resolve().parent / "doc_templates"


@cache
def environment() -> Environment:
    """The one Jinja environment of the HTML reference (autoescape on: it is HTML)."""
    env = Environment(loader=FileSystemLoader(str(TEMPLATES)), undefined=StrictUndefined,
                      autoescape=True, keep_trailing_newline=True, trim_blocks=True,
                      lstrip_blocks=True)
    env.globals.update(kind_page=kind_page, configuration_page=configuration_page,
                       constant_text=constant_text, version=__version__)
    return env


def constant_text(constant: Constant) -> str:
    """An assign's value as its robot file writes it (`true`, not Python's `True`)."""
    if constant.type == "boolean":
        return "true" if constant.value else "false"
    return str(constant.value)


def kind_page(name: str) -> str:
    return f"kind-{name}.html"


def configuration_page(name: str) -> str:
    return f"configuration-{name}.html"


@dataclass(frozen=True)
class AssignGroup:
    title: str
    constants: list[Constant]


# An assign's role is read from its name, the convention every shipped robot keeps
# (LEFT_WHISKER_PIN, TOUCH_PORT); everything else is calibration and settings.
def assign_groups(config: RobotConfiguration) -> list[AssignGroup]:
    """A configuration's assigns as pins, ports, and calibration and settings."""
    pins = [c for c in config.constants if c.name.endswith("_PIN") or c.name.endswith("_PINS")]
    ports = [c for c in config.constants if c.name.endswith("_PORT") and c not in pins]
    rest = [c for c in config.constants if c not in pins and c not in ports]
    groups = [AssignGroup("Pins", pins), AssignGroup("Ports", ports),
              AssignGroup("Calibration and settings", rest)]
    return [group for group in groups if group.constants]


def search_index(catalog: Catalog) -> list[dict[str, str]]:
    """What the search box finds: every kind, configuration, metamethod, parameter
    and assign, with the page (and anchor) it is on."""
    entries = []
    for entry in catalog.kinds.values():
        kind = entry.robot
        page = kind_page(kind.name)
        entries.append({"title": kind.name, "what": "robot kind", "text": kind.doc,
                        "url": page})
        for impl in kind.metamethods.values():
            entries.append({"title": f"{impl.named_signature}", "what": f"{kind.name}",
                            "text": impl.doc, "url": f"{page}#meta-{impl.name}"})
        for parameter in kind.parameters:
            entries.append({"title": parameter.name, "what": f"parameter of {kind.name}",
                            "text": parameter.doc, "url": f"{page}#param-{parameter.name}"})
        for setting in kind.settings:
            entries.append({"title": setting.name, "what": f"setting of {kind.name}",
                            "text": setting.doc, "url": f"{page}#setting-{setting.name}"})
    for config_entry in catalog.configurations.values():
        config = config_entry.robot
        page = configuration_page(config.name)
        entries.append({"title": config.name, "what": f"robot configuration of {config.kind}",
                        "text": config.doc, "url": page})
        for constant in config.constants:
            entries.append({"title": constant.name, "what": f"assign of {config.name}",
                            "text": constant_text(constant),
                            "url": f"{page}#assign-{constant.name}"})
    return entries


def implementation_table(catalog: Catalog) -> tuple[list[str], list[dict[str, object]]]:
    """(kind names, rows): one row per metamethod name, a cell per kind: the
    implementation or None; `varies` when the kinds disagree on its signature."""
    kinds = list(catalog.kinds)
    rows = []
    for name, found in catalog.metamethods().items():
        by_kind = {entry.name: impl for entry, impl in found}
        signatures = {impl.signature for impl in by_kind.values()}
        rows.append({"name": name, "cells": [by_kind.get(k) for k in kinds],
                     "varies": len(signatures) > 1,
                     "signature": next(iter(by_kind.values())).named_signature})
    return kinds, rows


def reads_environment(target_name: str) -> bool:
    """Whether programs of the target can take build parameters from their
    environment when they start (its back end says so)."""
    from commonlang import targets

    try:
        return targets.load(target_name).backend_plugin().parameters_at_run_time
    except targets.TargetError:
        return False


def site(catalog: Catalog) -> dict[str, str]:
    """{relative path: HTML text} of the whole reference."""
    env = environment()
    common = {"catalog": catalog, "search_index": search_index(catalog)}
    pages = {
        "index.html": env.get_template("index.html.jinja").render(**common, title="Robots"),
    }
    kinds, rows = implementation_table(catalog)
    pages["metamethods.html"] = env.get_template("metamethods.html.jinja").render(
        **common, title="Metamethods", kinds=kinds, rows=rows)
    kind_template = env.get_template("kind.html.jinja")
    for entry in catalog.kinds.values():
        pages[kind_page(entry.name)] = kind_template.render(
            **common, title=f"Robot kind {entry.name}", entry=entry, kind=entry.robot,
            configurations=catalog.configurations_of(entry.name),
            reads_environment=reads_environment(entry.robot.target))
    config_template = env.get_template("configuration.html.jinja")
    for config_entry in catalog.configurations.values():
        pages[configuration_page(config_entry.name)] = config_template.render(
            **common, title=f"Robot configuration {config_entry.name}", entry=config_entry,
            config=config_entry.robot, groups=assign_groups(config_entry.robot),
            kind_found=config_entry.robot.kind in catalog.kinds)
    return pages
