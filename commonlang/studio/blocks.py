"""A program's text as Blockly blocks: the syntax tree (parsed and checked by colc's
own front end) with the comments and blank lines layout.py finds, in Blockly's JSON
serialisation, so the page loads it as it is.

One stack holds the file: the comments before and between scripts, each script, the
metamethodscollection. A script's members (globals, user methods, its world) and a
block's statements are stacks inside it, in the text's order; so are a world's
objects and initial facts. A comment on a line of its
own is a comment block where it stood; a comment after code on its line is the
comment icon of the block that starts on that line. A block's `data` is "blank"
when a blank line came before it in the text, "tight" otherwise, so text.py writes
the same layout back; blocks the page creates have no data and get the usual one.

Expression blocks carry their type as the checker found it: a boolean socket takes
only boolean blocks, an int socket only int blocks. A fact (`at(hall)`) is no
expression: its block fits only the sockets of `achieve` and `observe`, and a
world's initial fact is a block of its own that fits only in the world.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import count, pairwise

from commonlang.frontend import syntax as s
from commonlang.studio.layout import Token, closing_brace, tokens

FAR = (10 ** 9, 0)

ARITHMETIC = ("+", "-", "*", "/", "%")
COMPARISON = ("<", ">", "<=", ">=")
EQUALITY = ("==", "!=")
LOGIC = ("&&", "||", "!&&", "!||")


@dataclass
class _Sequence:
    """A stack of blocks in the making: what lies between `start` and `end`."""

    start: tuple[int, int]      # (line, col)
    end: tuple[int, int]
    # (position, node or comment Token)
    items: list[tuple[tuple[int, int], s.Node | Token]] = field(default_factory=list)
    inner: list[_Sequence] = field(default_factory=list)     # the sequences nested in it


class NoBlock(Exception):
    """The program holds a form no block shows yet (`achieve` as a condition, a
    world's `goals from`): the page keeps it as text."""


def workspace_state(program: s.Program, text: str) -> dict:
    """Blockly's workspace JSON for a parsed (and preferably checked) program."""
    return _Converter(program, text).state()


class _Converter:
    def __init__(self, program, text) -> None:
        self.program = program
        self.toks = tokens(text)
        self.at = {t.start: t for t in self.toks}
        self.ids = count(1)
        self.trailing: dict[int, str] = {}          # id(node) -> comment text
        self.sequences: dict[int, _Sequence] = {}   # id(script or block) -> its sequence
        self.collection: _Sequence | None = None    # the metamethodscollection's
        self.top = _Sequence((0, 0), FAR)
        self._outline()
        self._place_comments()

    # ----- where everything is ------------------------------------------------

    def _outline(self) -> None:
        top = self.top
        for script in self.program.scripts:
            top.items.append(((script.line, script.col), script))
            brace = closing_brace(self.toks, (script.line, script.col))
            body = _Sequence((script.line, script.col), brace.start if brace else FAR)
            members = sorted(script.globals + script.methods + script.worlds,
                             key=lambda m: (m.line, m.col))
            body.items = [((m.line, m.col), m) for m in members]
            top.inner.append(body)
            self.sequences[id(script)] = body
            for world in script.worlds:
                body.inner.append(self._world(world))
            for method in script.methods:
                body.inner.append(self._block(method.body))
        keyword = next((t for t in self.toks if t.text == "metamethodscollection"
                        and t.kind == "word"), None)
        if keyword is not None:
            top.items.append((keyword.start, self.program))
            brace = closing_brace(self.toks, keyword.start)
            decls = _Sequence(keyword.start, brace.start if brace else FAR,
                              [((m.line, m.col), m) for m in self.program.metamethods])
            top.inner.append(decls)
            self.collection = decls

    def _world(self, world: s.World) -> _Sequence:
        """The world block's entries, objects and facts in the text's order (the
        syntax tree keeps them apart), with the comments between them."""
        if world.goal_topics:
            first = world.goal_topics[0]
            raise NoBlock(f"line {first.line}: `goals from` has no block yet")
        brace = closing_brace(self.toks, (world.line, world.col))
        entries = sorted(world.objects + world.facts, key=lambda e: (e.line, e.col))
        seq = _Sequence((world.line, world.col), brace.start if brace else FAR,
                        [((e.line, e.col), e) for e in entries])
        self.sequences[id(world)] = seq
        return seq

    def _block(self, block: s.Block) -> _Sequence:
        seq = _Sequence((block.line, block.col), (block.end_line, block.end_col),
                        [((x.line, x.col), x) for x in block.statements])
        self.sequences[id(block)] = seq
        for statement in block.statements:
            for inner in _inner_blocks(statement):
                seq.inner.append(self._block(inner))
        return seq

    def _nodes_by_line(self):
        """{line: [(col, node)]}: what a trailing comment may belong to."""
        found = {}

        def walk(seq) -> None:
            for position, item in seq.items:
                if not isinstance(item, s.Program):
                    found.setdefault(position[0], []).append((position[1], item))
            for inner in seq.inner:
                walk(inner)
        walk(self.top)
        return found

    def _place_comments(self) -> None:
        by_line = self._nodes_by_line()
        for token in self.toks:
            if token.kind != "comment":
                continue
            if token.trailing:
                owners = [node for col, node in sorted(by_line.get(token.line, []),
                                                       key=lambda x: x[0])
                          if col < token.col]
                if owners and id(owners[-1]) not in self.trailing:
                    self.trailing[id(owners[-1])] = token.text
                    continue
            seq = self.top
            while True:
                inside = [x for x in seq.inner if x.start < token.start < x.end]
                if not inside:
                    break
                seq = inside[0]
            seq.items.append((token.start, token))
        self._sort(self.top)

    def _sort(self, seq) -> None:
        seq.items.sort(key=lambda item: item[0])
        for inner in seq.inner:
            self._sort(inner)

    # ----- blocks --------------------------------------------------------------

    def state(self) -> dict:
        first = self._stack(self.top.items, self._top_block)
        blocks = []
        if first is not None:
            first["x"], first["y"] = 20, 20
            blocks.append(first)
        return {"blocks": {"languageVersion": 0, "blocks": blocks}}

    def _stack(self, items, make):
        """The blocks of a sequence chained by their `next` connections."""
        head = previous = None
        for position, item in items:
            block = self._comment(item) if isinstance(item, Token) else make(item)
            token = self.at.get(position)
            block["data"] = "blank" if token is not None and token.blank_before else "tight"
            note = self.trailing.get(id(item))
            if note is not None:
                block["icons"] = {"comment": {"text": note, "pinned": False,
                                              "height": 80, "width": 200}}
            if previous is None:
                head = block
            else:
                previous["next"] = {"block": block}
            previous = block
        return head

    def _new(self, kind, **parts):
        block = {"type": kind, "id": f"b{next(self.ids)}"}
        block.update({k: v for k, v in parts.items() if v})
        return block

    def _comment(self, token):
        return self._new("cl_comment", fields={"TEXT": token.text})

    def _top_block(self, item):
        if isinstance(item, s.Script):
            targets = self._chain([self._new("cl_target", fields={"KIND": p.kind,
                                                                  "CONFIG": p.config})
                                   for p in item.targets])
            inputs = {}
            if targets:
                inputs["TARGETS"] = {"block": targets}
            members = self._stack(self.sequences[id(item)].items, self._member)
            if members:
                inputs["MEMBERS"] = {"block": members}
            return self._new("cl_script", fields={"NAME": item.name}, inputs=inputs)
        inputs = {}
        head = self._stack(self.collection.items, self._meta_decl)
        if head:
            inputs["DECLS"] = {"block": head}
        return self._new("cl_metamethods", inputs=inputs)

    @staticmethod
    def _chain(blocks):
        for a, b in pairwise(blocks):
            a["next"] = {"block": b}
        return blocks[0] if blocks else None

    def _meta_decl(self, decl):
        return self._new("cl_meta_decl", fields={"TYPE": decl.return_type, "NAME": decl.name,
                                                 "PARAMS": _params(decl.params)})

    def _member(self, member):
        if isinstance(member, s.World):
            head = self._stack(self.sequences[id(member)].items, self._world_entry)
            return self._new("cl_world", inputs={"ENTRIES": {"block": head}} if head else None)
        if isinstance(member, s.GlobalVar):
            return self._new("cl_global", fields={"TYPE": member.type, "NAME": member.name},
                             inputs=self._value_input("INIT", member.init))
        body = self._body(member.body)
        return self._new("cl_method", fields={"TYPE": member.return_type, "NAME": member.name,
                                              "PARAMS": _params(member.params)},
                         inputs={"BODY": body} if body else None)

    def _world_entry(self, entry):
        if isinstance(entry, s.WorldObjects):
            return self._new("cl_objects", fields={"TYPE": entry.type,
                                                   "NAMES": ", ".join(entry.names)})
        return self._new("cl_world_fact", fields=_fact_fields(entry))

    def _fact(self, fact):
        return self._new("cl_fact", fields=_fact_fields(fact))

    def _body(self, block):
        head = self._stack(self.sequences[id(block)].items, self._statement)
        return {"block": head} if head else None

    def _value_input(self, name, expr):
        return {name: {"block": self._expr(expr)}} if expr is not None else {}

    def _statement(self, node):
        if isinstance(node, s.VarDecl):
            return self._new("cl_var", fields={"TYPE": node.type, "NAME": node.name},
                             inputs=self._value_input("INIT", node.init))
        if isinstance(node, s.Assign):
            return self._new("cl_assign", fields={"NAME": node.target, "OP": node.op},
                             inputs=self._value_input("VALUE", node.value))
        if isinstance(node, s.Increment):
            return self._new("cl_incr", fields={"NAME": node.target, "OP": node.op})
        if isinstance(node, s.CallStmt):
            return self._call("cl_call_stmt", node.call)
        if isinstance(node, s.Return):
            return self._new("cl_return", inputs=self._value_input("VALUE", node.value))
        if isinstance(node, s.If):
            return self._if(node)
        if isinstance(node, s.While):
            inputs = self._value_input("COND", node.condition)
            body = self._body(node.body)
            if body:
                inputs["DO"] = body
            return self._new("cl_while", inputs=inputs)
        if isinstance(node, s.For):
            inputs = self._value_input("COND", node.condition)
            for name, part in (("INIT", node.init), ("STEP", node.step)):
                if part is not None:
                    inputs[name] = {"block": self._statement(part)}
            body = self._body(node.body)
            if body:
                inputs["DO"] = body
            return self._new("cl_for", inputs=inputs)
        if isinstance(node, s.Achieve):
            inputs = {f"FACT{i}": {"block": self._fact(f)} for i, f in enumerate(node.facts)}
            return self._new("cl_achieve", inputs=inputs,
                             extraState={"facts": len(node.facts)})
        if isinstance(node, s.Observe):
            return self._new("cl_observe", fields={"HOLDS": "true" if node.holds else "false"},
                             inputs={"FACT": {"block": self._fact(node.fact)}})
        if isinstance(node, s.Block):
            body = self._body(node)
            return self._new("cl_block", inputs={"DO": body} if body else None)
        raise AssertionError(f"no block for {type(node).__name__}")

    def _if(self, node):
        inputs, branch, otherwise = {}, 0, node
        while isinstance(otherwise, s.If):
            inputs.update(self._value_input(f"IF{branch}", otherwise.condition))
            body = self._body(otherwise.then)
            if body:
                inputs[f"DO{branch}"] = body
            branch += 1
            otherwise = otherwise.otherwise
        if otherwise is not None:
            body = self._body(otherwise)
            if body:
                inputs["ELSE"] = body
        return self._new("cl_if", inputs=inputs,
                         extraState={"elseif": branch - 1, "else": otherwise is not None})

    def _call(self, kind, call):
        callee = call.callee
        params = getattr(callee, "params", None)
        if params is not None and len(params) == len(call.args):
            shape = [[p.type, p.name] for p in params]
            returns = callee.return_type
        else:
            shape = [[a.type, f"arg{i + 1}"] for i, a in enumerate(call.args)]
            returns = call.type
        inputs = {}
        for i, arg in enumerate(call.args):
            inputs.update(self._value_input(f"ARG{i}", arg))
        return self._new(kind, inputs=inputs, extraState={
            "name": call.name, "params": shape, "returns": returns,
            "meta": isinstance(callee, s.MetamethodDecl) or call.name[:1].isupper()})

    def _expr(self, e):
        if isinstance(e, s.IntLiteral):
            return self._new("cl_int", fields={"NUM": str(e.value)})
        if isinstance(e, s.BoolLiteral):
            return self._new("cl_bool", fields={"VALUE": "true" if e.value else "false"})
        if isinstance(e, s.StringLiteral):
            return self._new("cl_string", fields={"TEXT": e.value})
        if isinstance(e, s.VarRef):
            return self._new("cl_var_ref", fields={"NAME": e.name},
                             extraState={"type": e.type})
        if isinstance(e, s.Call):
            return self._call("cl_call", e)
        if isinstance(e, s.Unary):
            kind = "cl_not" if e.op == "!" else "cl_neg"
            return self._new(kind, inputs=self._value_input("VALUE", e.operand))
        if isinstance(e, s.Binary):
            inputs = {**self._value_input("A", e.left), **self._value_input("B", e.right)}
            if e.op == "+" and _is_text(e):
                return self._new("cl_concat", inputs=inputs)
            kind = ("cl_arith" if e.op in ARITHMETIC else "cl_compare" if e.op in COMPARISON
                    else "cl_equal" if e.op in EQUALITY else "cl_logic")
            return self._new(kind, fields={"OP": e.op}, inputs=inputs)
        if isinstance(e, s.AchieveExpr):
            raise NoBlock(f"line {e.line}: `achieve` as a condition has no block yet")
        raise AssertionError(f"no block for {type(e).__name__}")


def _is_text(e):
    """Whether a `+` joins text (checked: its type; unchecked: a string operand)."""
    if e.type is not None:
        return e.type == s.STRING
    return any(isinstance(x, s.StringLiteral) or (isinstance(x, s.Binary) and x.op == "+"
                                                   and _is_text(x)) for x in (e.left, e.right))


def _fact_fields(fact) -> dict:
    return {"NAME": fact.name, "ARGS": ", ".join(fact.args)}


def _params(params) -> str:
    return ", ".join(f"{p.type} {p.name}" for p in params)


def _inner_blocks(statement):
    """The blocks `{ ... }` a statement holds directly."""
    if isinstance(statement, s.Block):
        return [statement]
    if isinstance(statement, s.If):
        out, node = [], statement
        while isinstance(node, s.If):
            out.append(node.then)
            node = node.otherwise
        if node is not None:
            out.append(node)
        return out
    if isinstance(statement, (s.While, s.For)):
        return [statement.body]
    return []
