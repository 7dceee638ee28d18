"""Today's robot files as text: the migrated kind or configuration, laid out as the
shipped ones are (two-space XML indentation, native code in CDATA four spaces in).

A small writer of its own rather than lxml's serializer: lxml cannot place CDATA and
comments with the layout a person then edits by hand.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.sax.saxutils import escape, quoteattr


@dataclass
class NewMetamethod:
    name: str
    returns: str
    params: list[tuple[str, str]]   # (type, name) in today's types
    body: str
    doc: str


@dataclass
class NewParameter:
    name: str
    type: str
    default: str | None
    required: bool
    doc: str


@dataclass
class NewKind:
    name: str
    target: str
    board: str | None
    comment: str
    doc: str
    # (module, names, alias)
    imports: list[tuple[str, tuple[str, ...], str]] = field(default_factory=list)
    parameters: dict[str, NewParameter] = field(default_factory=dict)     # by name
    globals: str = ""
    setup: str = ""
    main: str = ""
    helpers: list[tuple[str, str]] = field(default_factory=list)      # (name, text)
    metamethods: list[NewMetamethod] = field(default_factory=list)


@dataclass
class NewConfiguration:
    name: str
    kind: str
    comment: str
    doc: str
    assigns: list[tuple[str, str, str]] = field(default_factory=list)  # (name, type, value)
    helpers: list[tuple[str, str]] = field(default_factory=list)       # (name, text)


def _cdata(text: str, depth: int = 2) -> str:
    """Native code in CDATA, indented under its element (]]> split across sections)."""
    pad = "  " * depth
    lines = "\n".join((pad + line) if line.strip() else "" for line in text.split("\n"))
    lines = lines.replace("]]>", "]]]]><![CDATA[>")
    return f"<![CDATA[\n{lines}\n{'  ' * (depth - 1)}]]>"


def _comment(text: str) -> str:
    return "<!--\n" + "\n".join(f"  {line}" if line else "" for line in
                                text.replace("--", "- -").split("\n")) + "\n-->"


def _one_line(text: str) -> str:
    return escape(" ".join(text.split()))


def kind_text(kind: NewKind) -> str:
    board = f" board={quoteattr(kind.board)}" if kind.board else ""
    out = ['<?xml version="1.0" encoding="UTF-8"?>', _comment(kind.comment),
           f"<robot-kind name={quoteattr(kind.name)} target={quoteattr(kind.target)}{board}>",
           f"  <doc>{_one_line(kind.doc)}</doc>"]
    for module, names, alias in kind.imports:
        attributes = (f" names={quoteattr(', '.join(names))}" if names else "") + \
                     (f" as={quoteattr(alias)}" if alias else "")
        out.append(f"  <import{attributes}>{escape(module)}</import>")
    for parameter in kind.parameters.values():
        attributes = f" name={quoteattr(parameter.name)}"
        if parameter.type != "string":
            attributes += f" type={quoteattr(parameter.type)}"
        if parameter.default is not None:
            attributes += f" default={quoteattr(parameter.default)}"
        if parameter.required:
            attributes += ' required="true"'
        out.append(f"  <parameter{attributes}><doc>{_one_line(parameter.doc)}</doc></parameter>")
    for tag in ("globals", "setup", "main"):
        text = getattr(kind, tag)
        if text.strip():
            out.append(f"  <{tag}>{_cdata(text)}</{tag}>")
    for name, text in kind.helpers:
        out.append(f"  <helper name={quoteattr(name)}>{_cdata(text)}</helper>")
    for method in kind.metamethods:
        returns = f" returns={quoteattr(method.returns)}" if method.returns != "void" else ""
        out.append(f"  <metamethod name={quoteattr(method.name)}{returns}>")
        out.append(f"    <doc>{_one_line(method.doc)}</doc>")
        for type_, name in method.params:
            out.append(f"    <param name={quoteattr(name)} type={quoteattr(type_)}/>")
        out.append(f"    <body>{_cdata(method.body, 3)}</body>")
        out.append("  </metamethod>")
    out.append("</robot-kind>")
    return "\n".join(out) + "\n"


def configuration_text(config: NewConfiguration) -> str:
    out = ['<?xml version="1.0" encoding="UTF-8"?>', _comment(config.comment),
           f"<robot-configuration name={quoteattr(config.name)} kind={quoteattr(config.kind)}>",
           f"  <doc>{_one_line(config.doc)}</doc>"]
    for name, type_, value in config.assigns:
        attributes = f" name={quoteattr(name)}" + \
                     (f" type={quoteattr(type_)}" if type_ != "int" else "")
        out.append(f"  <assign{attributes}>{escape(value)}</assign>")
    for name, text in config.helpers:
        out.append(f"  <helper name={quoteattr(name)}>{_cdata(text)}</helper>")
    out.append("</robot-configuration>")
    return "\n".join(out) + "\n"
