"""Lowering: a checked script and one robot -> the target-neutral ir.Program.

Decides, for one target pair: final names (user identifiers that collide with the
target's keywords and builtins or with names the robot files define get a `_`
suffix, deterministically), what to do with calls to metamethods the robot kind
lacks (docs/language.md#missing-metamethods: a statement is left out, an expression
becomes the default value, one warning per call site), which metamethods and helpers are reachable,
and folds constant int arithmetic.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Container
from typing import TYPE_CHECKING

from commonlang.frontend import syntax as s
from commonlang.frontend.constant_eval import try_evaluate
from commonlang.frontend.syntax import BOOLEAN, INT, STRING
from commonlang.middle import ir
from commonlang.middle.int_wrapping import wrap_function
from commonlang.middle.operand_order import order_function
from commonlang.robots.parameters import value_of

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.frontend.checker import CheckedProgram, CheckedScript
    from commonlang.robots.model import Helper, Robot
    from commonlang.targets import Target

DEFAULTS: dict[str, int | bool | str] = {INT: 0, BOOLEAN: False, STRING: ""}
DEFAULT_TEXT = {INT: "0", BOOLEAN: "false", STRING: '""'}
def fresh(name: str, taken: Container[str]) -> str:
    """`name`, or the first of name_, name_2, name_3, ... not in `taken`."""
    if name not in taken:
        return name
    candidate, n = f"{name}_", 2
    while candidate in taken:
        candidate, n = f"{name}_{n}", n + 1
    return candidate


# fields of syntax nodes that never hold a child: positions, names, spellings, values;
# and what the checker fills in (type, symbol, callee: references to nodes elsewhere
# in the tree, and memos), the fields __init__ does not take
_NOT_CHILDREN = {"int", "str", "bool", "str | None"}
_children_of: dict[type, tuple[str, ...]] = {}


def _children(cls: type) -> tuple[str, ...]:
    """The fields of a syntax node class that may hold child nodes."""
    if cls not in _children_of:
        _children_of[cls] = tuple(f.name for f in dataclasses.fields(cls)
                                  if f.init and f.type not in _NOT_CHILDREN)
    return _children_of[cls]


class _Taken:
    """The names a new local may not take: the program's (one big set, shared) and
    those of the enclosing blocks. A view, not a union: copying the program's names
    for every local made lowering quadratic in the number of methods."""

    def __init__(self, program_names, scopes) -> None:
        self.program_names, self.scopes = program_names, scopes

    def __contains__(self, name) -> bool:
        return name in self.program_names or any(name in scope for scope in self.scopes)


class Lowering:
    def __init__(self, checked_program, checked_script, robot, target, reporter, source_file,
                 defines=None) -> None:
        self.defines = defines or {}
        self.program = checked_program.program
        self.metamethod_decls = checked_program.metamethods
        self.script = checked_script
        self.robot = robot
        self.target = target
        # the questions whose answer depends on the language (backends/backend.py)
        self.backend = target.backend_plugin()
        self.report = reporter
        self.source_file = source_file
        self.implemented = robot.kind.metamethods
        self.called_meta: set[str] = set()
        self.may_fault = False     # a division whose divisor may be 0 (or -1) at run time
        self.runtime: set[str] = set()
        self.names: dict[s.Symbol | s.Method, str] = {}    # -> its final name
        self.method_names: dict[str, str] = {}   # method name -> final name
        self.written_globals: list[str] = []   # by the function being lowered
        self.visible: list[set[str]] = [set()]  # the names of its enclosing blocks

    # ----- program ---------------------------------------------------------------

    def run(self) -> ir.Program:
        kind, config = self.robot.kind, self.robot.config
        script = self.script.script
        functions = {}
        # bodies first: which metamethods are called decides the reserved names
        # (through the helpers they reach), and names are assigned afterwards
        bodies = {m.name: m for m in script.methods if self.script.methods.get(m.name) is m}
        metamethods = self._reachable_metamethods(bodies.values())
        self.fault = kind.fault if self.may_fault else None
        helpers = self._reachable_helpers(metamethods)
        self.local_reserved, self.reserved = self._reserved_names(helpers)
        taken = set(self.reserved)
        for symbol in self.script.globals:
            self.names[symbol] = fresh(symbol.name, taken)
            taken.add(self.names[symbol])
        for name in bodies:
            final = name if name in ("loop", "setup") else fresh(name, taken)
            self.method_names[name] = final
            taken.add(final)
        self.global_names = taken
        self.local_taken = self.local_reserved | set(self.names.values()) | \
            set(self.method_names.values())
        # (computed once: a union per function would make lowering quadratic)
        self.script_globals = {self.names[g.symbol] for g in self.script.script.globals
                               if g.symbol is not None}
        self.temporaries_avoid = self.local_taken | self.global_names
        # goals (planning/onboard.py): the back end writes these members itself
        hooks = getattr(script, "goal_hooks", None)
        parts = dict(hooks.parts) if hooks is not None else {}
        for name, method in bodies.items():
            function = self._function(method)
            if name in parts:
                functions[name] = self._goal_runtime(function, hooks, parts[name])
            else:
                functions[name] = self._semantics(function)
        globals_ = [ir.Declare(self.names[g.symbol], g.type,
                               self._expr(g.init) if g.init is not None
                               else ir.Const(g.type, DEFAULTS[g.type]), g.line)
                    for g in script.globals if g.symbol is not None]
        setup = functions.pop("setup", None) or ir.Function("setup", "void", [], [], script.line)
        loop = functions.pop("loop", None)
        if loop is None:
            # a script without loop() idles after its setup (docs/language.md#loop-and-setup)
            loop = ir.Function("loop", "void", [], [ir.Idle(script.line)], script.line)
        return ir.Program(
            script=script.name, source_file=self.source_file,
            source_path=self.program.file, kind=kind, config=config,
            imports=self._used_imports(), constants=list(config.constants),
            parameters=self._parameters(), helpers=helpers,
            metamethods=metamethods, globals=globals_, setup=setup, loop=loop,
            functions=list(functions.values()), runtime=self.runtime, fault=self.fault)

    def _goal_runtime(self, function, hooks, part):
        """A generated goal member as the ir.GoalRuntime its back end writes."""
        say = self.method_names.get(hooks.say, "") if hooks.tables.log else ""
        requests = hooks.tables.requests is not None
        return ir.GoalRuntime(function.name, function.return_type, function.params, [],
                              function.line, [], tables=hooks.tables, part=part,
                              act=self.method_names[hooks.act], say=say,
                              listen=self.method_names[hooks.listen] if requests else "",
                              answer=self.method_names[hooks.answer] if requests else "")

    def _semantics(self, function):
        """What the target's own semantics leave to lowering
        (docs/language.md#same-on-every-robot)."""
        global_names = self.script_globals
        if self.target.int_overflow == "unbounded":
            function, wrapped = wrap_function(function, global_names)
            if wrapped:
                self.runtime.add("wrap")
        if self.target.operand_order == "unspecified":
            function = order_function(function, global_names, self.temporaries_avoid)
        return function

    def _reachable_metamethods(self, methods):
        for method in methods:
            self._scan_calls(method.body)
        order = [d.name for d in self.program.metamethods]
        return [self.implemented[name] for name in order if name in self.called_meta]

    def _scan_calls(self, node) -> None:
        """Collect the implemented metamethods a syntax subtree calls, and whether it
        divides by something that may be zero."""
        if (isinstance(node, s.Binary) and node.op in ("/", "%")
                and _needs_check(node.right)) or \
                (isinstance(node, s.Assign) and node.op == "/=" and _needs_check(node.value)):
            self.may_fault = True
        if isinstance(node, s.Call):
            if isinstance(node.callee, s.MetamethodDecl) and node.name in self.implemented:
                self.called_meta.add(node.name)
            for arg in node.args:
                self._scan_calls(arg)
            return
        for key in _children(type(node)):
            value = getattr(node, key)
            if isinstance(value, s.Node):
                self._scan_calls(value)
            elif isinstance(value, list):
                for item in value:
                    if isinstance(item, s.Node):
                        self._scan_calls(item)

    def _reachable_helpers(self, metamethods):
        """The helpers whose name, or a name they define, emitted native code
        mentions (transitively); also records
        in self.mentioned every name the emitted native code uses."""
        kind = self.robot.kind
        mentioned = set()
        for code in (kind.globals, kind.setup, kind.main, self.fault):
            if code is not None:
                mentioned |= self.backend.identifiers(code.text)
        for impl in metamethods:
            mentioned |= self.backend.identifiers(impl.body.text)
        self.mentioned = mentioned
        provides = {h.name: {h.name} | self.backend.defined_names(h.code.text)
                    for h in self.available_helpers}
        reached = set()
        changed = True
        while changed:
            changed = False
            for helper in self.available_helpers:
                if helper.name not in reached and provides[helper.name] & mentioned:
                    reached.add(helper.name)
                    mentioned |= self.backend.identifiers(helper.code.text)
                    changed = True
        return [h for h in self.available_helpers if h.name in reached]

    @property
    def available_helpers(self) -> list[Helper]:
        """The robot's helpers, then the back end's runtime helpers (its service
        layer, docs/runtime.md) that no robot file replaces by name."""
        own = self.robot.helpers
        names = {h.name for h in own}
        return own + [h for h in self.backend.runtime_helpers() if h.name not in names]

    def _parameters(self):
        """(Parameter, build-time value or None) for each parameter emitted code uses.

        A required parameter without a value is an error on compiled targets; a
        Python program can still get it from its environment when it starts.
        """
        out = []
        for parameter in self.robot.kind.parameters:
            if parameter.name not in self.mentioned:
                continue
            value = value_of(parameter, self.defines)
            if value is None and parameter.required and \
                    not self.backend.parameters_at_run_time:
                self.report.error(f"robot kind '{self.robot.kind.name}' needs the parameter "
                                  f"'{parameter.name}': build with -D {parameter.name}=VALUE",
                                  parameter.file, parameter.line, code="E0505",
                                  fields={"parameter": parameter.name})
            out.append((parameter, value))
        return out

    def _used_imports(self):
        """The kind's imports the emitted native code needs, as its back end keeps
        them (Python trims `from m import a, b` to the names used; a C++ include
        stays whole)."""
        used = []
        for imp in self.robot.kind.imports:
            kept = self.backend.used_import(imp, self.mentioned)
            if kept is not None:
                used.append(kept)
        return used

    def _reserved_names(self, helpers):
        """(names a user local may not take, names a user global may not take).

        A local or parameter only has to avoid what its function body could
        mean by it: keywords and builtins, and the constants, helpers,
        metamethods and imports of the robot. A global or method must also
        avoid every top-level name the robot's native code may define.
        """
        kind, config = self.robot.kind, self.robot.config
        local = set(self.target.reserved)
        local |= {c.name for c in config.constants}
        local |= {h.name for h in self.available_helpers}
        local |= set(kind.metamethods)
        for imp in kind.imports:
            local |= set(imp.names) | {imp.bound_name}
        top = set(local)
        for helper in helpers:
            top |= self.backend.identifiers(helper.code.text)
        for code in (kind.globals, kind.setup, kind.main):
            if code is not None:
                top |= self.backend.identifiers(code.text)
        return local, top

    # ----- functions and statements ------------------------------------------------

    def _function(self, method: s.Method) -> ir.Function:
        self.visible = [set()]
        self.written_globals = []
        params = []
        for param in method.params:
            if param.symbol is None:
                continue
            params.append((self._local_name(param.symbol), param.type))
        body = self._block_body(method.body.statements, new_scope=False)
        return ir.Function(self.method_names[method.name], method.return_type, params, body,
                           method.line, sorted(set(self.written_globals)))

    def _local_name(self, symbol):
        name = fresh(symbol.name, _Taken(self.local_taken, self.visible))
        self.names[symbol] = name
        self.visible[-1].add(name)
        return name

    def _block_body(self, statements, new_scope=True):
        if new_scope:
            self.visible.append(set())
        out = []
        for st in statements:
            lowered = self._statement(st)
            if lowered is not None:
                out.append(lowered)
        if new_scope:
            self.visible.pop()
        return out

    def _target_name(self, symbol):
        if symbol.role == "global":
            self.written_globals.append(self.names[symbol])
        return self.names[symbol]

    def _statement(self, st):
        if isinstance(st, s.VarDecl):
            init = self._expr(st.init) if st.init is not None else \
                ir.Const(st.type, DEFAULTS[st.type])
            return ir.Declare(self._local_name(st.symbol), st.type, init, st.line)
        if isinstance(st, s.Assign):
            value = self._expr(st.value)
            if st.symbol.type == STRING and st.value.type == INT:
                value = ir.ToString(value)
            if st.op == "/=":
                # x /= e is x = x / e, where the division may fault like any other
                quotient = self._division("/", ir.Var(self._target_name(st.symbol), INT),
                                          value, st.value, st.line)
                return ir.Assign(self._target_name(st.symbol), "=", quotient, INT, st.line)
            return ir.Assign(self._target_name(st.symbol), st.op, value, st.symbol.type, st.line)
        if isinstance(st, s.Increment):
            return ir.Increment(self._target_name(st.symbol), 1 if st.op == "++" else -1, st.line)
        if isinstance(st, s.CallStmt):
            call = self._call(st.call, statement=True)
            return call if isinstance(call, ir.Omitted) else ir.Evaluate(call, st.line)
        if isinstance(st, s.Block):
            return ir.Block(self._block_body(st.statements), st.line)
        if isinstance(st, s.If):
            otherwise = None
            if isinstance(st.otherwise, s.If):
                otherwise = [self._statement(st.otherwise)]
            elif st.otherwise is not None:
                otherwise = self._block_body(st.otherwise.statements)
            return ir.If(self._expr(st.condition), self._block_body(st.then.statements),
                         otherwise, st.line)
        if isinstance(st, s.While):
            return ir.While(self._expr(st.condition), self._block_body(st.body.statements),
                            st.line)
        if isinstance(st, s.For):
            self.visible.append(set())
            init = self._statement(st.init) if st.init is not None else None
            condition = self._expr(st.condition) if st.condition is not None else None
            step = self._statement(st.step) if st.step is not None else None
            body = self._block_body(st.body.statements)
            self.visible.pop()
            return ir.For(init, condition, step, body, st.line)
        if isinstance(st, s.Return):
            return ir.Return(self._expr(st.value) if st.value is not None else None, st.line)
        raise AssertionError(f"unknown statement {st!r}")

    # ----- expressions ------------------------------------------------------------

    def _expr(self, expr):
        if expr.type == INT and not isinstance(expr, s.IntLiteral):
            value = try_evaluate(expr)
            if value is not None:
                return ir.Const(INT, value)
        if isinstance(expr, (s.IntLiteral, s.BoolLiteral, s.StringLiteral)):
            return ir.Const(expr.type, expr.value)
        if isinstance(expr, s.VarRef):
            return ir.Var(self.names[expr.symbol], expr.type)
        if isinstance(expr, s.Call):
            return self._call(expr, statement=False)
        if isinstance(expr, s.Unary):
            return ir.Unary(expr.op, self._expr(expr.operand), expr.type)
        if isinstance(expr, s.Binary):
            left, right = self._expr(expr.left), self._expr(expr.right)
            if expr.op == "+" and expr.type == STRING:
                if expr.left.type == INT:
                    left = ir.ToString(left)
                if expr.right.type == INT:
                    right = ir.ToString(right)
            elif expr.op in ("/", "%"):
                return self._division(expr.op, left, right, expr.right,
                                      expr.op_line or expr.line)
            return ir.Binary(expr.op, left, right, expr.type)
        raise AssertionError(f"unknown expression {expr!r}")

    def _division(self, op, left, right, divisor, line):
        """`/` or `%`: C rules through a runtime helper; one that checks for zero
        (and INT32_MIN / -1) unless the divisor is a constant that is neither."""
        helper = "c_div" if op == "/" else "c_mod"
        self.runtime.add(helper)
        if isinstance(right, ir.Default) and right.value == 0:
            pair = f"({self.robot.kind.name}, {self.robot.config.name})"
            self.report.warning(
                f"'{right.metamethod}' evaluates to 0 on {pair}, so this "
                f"{'division' if op == '/' else 'remainder'} faults there whenever it runs",
                self.program.file, divisor.line, divisor.col, len(right.metamethod),
                notes=["division by zero stops the robot (docs/language.md#division-by-zero)"],
                code="W0301")
        if not _needs_check(divisor):
            line = 0
        else:
            self.runtime |= {"checked_" + helper[2:], "fault"}
        return ir.Binary(op, left, right, INT, line)

    def _call(self, call, statement):
        callee = call.callee
        if isinstance(callee, s.MetamethodDecl):
            if call.name not in self.implemented:
                self._warn_missing(call, statement, callee.return_type)
                if statement:
                    return ir.Omitted(call.name, call.line)
                return ir.Default(callee.return_type, DEFAULTS[callee.return_type],
                                  call.name)
            return ir.Call(call.name, [self._expr(a) for a in call.args], callee.return_type, True)
        return ir.Call(self.method_names[call.name], [self._expr(a) for a in call.args],
                       callee.return_type, False)

    def _warn_missing(self, call, statement, return_type) -> None:
        pair = f"({self.robot.kind.name}, {self.robot.config.name})"
        if statement:
            effect = "the call is left out of that program"
        else:
            effect = f"the call evaluates to {DEFAULT_TEXT[return_type]} there"
        self.report.warning(f"metamethod '{call.name}' is not implemented by robot kind "
                            f"'{self.robot.kind.name}' (target {pair}); {effect}",
                            self.program.file, call.line, call.col, len(call.name),
                            code="W0401", fields={"metamethod": call.name,
                                                  "kind": self.robot.kind.name})


def _needs_check(divisor) -> bool:
    """Whether a divisor may be 0 or -1 at run time, so that its division needs the
    checked helper (a constant 0 is a compile error)."""
    return try_evaluate(divisor) in (None, -1)


def lower(checked_program: CheckedProgram, checked_script: CheckedScript, robot: Robot,
          target: Target, reporter: Reporter, source_file: str,
          defines: dict[str, str] | None = None) -> ir.Program:
    """Build the ir.Program of one script for one target pair."""
    return Lowering(checked_program, checked_script, robot, target, reporter, source_file,
                    defines).run()
