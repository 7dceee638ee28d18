"""Static checks (docs/language.md#diagnostics): names, scopes, types, returns, naming rules.

`check(program, robots, reporter)` annotates the syntax tree in place — every
expression gets its `type`, every reference its `symbol` or `callee` — and reports
every problem it finds to the reporter, so one run shows all errors of a file.
Checks that need robot files (missing implementations, signature mismatches) run
here too, given the robots the target pairs resolved to.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from commonlang.frontend import syntax as s
from commonlang.frontend.constant_eval import ConstantError, NotConstant, evaluate
from commonlang.frontend.expressions import ARITHMETIC, EQUALITY, LOGICAL, RELATIONAL
from commonlang.frontend.syntax import BOOLEAN, INT, STRING, VOID, Symbol

if TYPE_CHECKING:
    from commonlang.diagnostics import Reporter
    from commonlang.frontend.check_memo import CheckMemo

# docs/language.md, Limits: what every target can compile. Python, the EV3's language,
# is the narrow one: "too many statically nested blocks" past 20 loops, and a
# RecursionError compiling an expression some 3,000 operators deep (lowering may wrap
# each level once more, so 1,000 leaves room).
MAX_LOOP_NESTING = 20
MAX_EXPRESSION_DEPTH = 1000
# levels the generated code brackets (see Checker._depth), with the 64 bracket levels
# the script may write itself and a few of its own, stay under Python's 200
MAX_BRACKETED = 100
_BRACKETED = {"/", "%", "==", "!=", "<", ">", "<=", ">="}

SPECIAL_METHODS = {"loop": "the robot calls it forever", "setup": "it runs once at start"}


@dataclass
class CheckedScript:
    script: s.Script
    methods: dict[str, s.Method] = field(default_factory=dict)
    globals: list[Symbol] = field(default_factory=list)      # in order


@dataclass
class CheckedProgram:
    program: s.Program
    scripts: list[CheckedScript]
    metamethods: dict[str, s.MetamethodDecl]


def article(type_name: str) -> str:
    """'an int', 'a string': the type with its indefinite article."""
    return ("an " if type_name[0] in "aeiou" else "a ") + type_name


# the note of an unknown metamethod no name is close to; robots/hints.py makes it the
# declaration the robots implement once they are known
DECLARE_NOTE = "declare it in metamethodscollection:"


def _closest(name, candidates) -> list:
    """The name meant, as a list of at most one (sorted, so the same run twice
    suggests the same): the same name in another case first (`turnLeft` for
    `TurnLeft`), else the closest."""
    candidates = sorted(candidates)
    same = [c for c in candidates if c.lower() == name.lower() and c != name]
    return (same or difflib.get_close_matches(name, candidates, n=1, cutoff=0.7))[:1]


def _did_you_mean(close):
    return f"did you mean '{close[0]}'?" if close else None


class _Scope:
    def __init__(self, parent=None) -> None:
        self.parent = parent
        self.names: dict[str, Symbol] = {}

    def lookup(self, name):
        scope = self
        while scope is not None:
            if name in scope.names:
                return scope.names[name]
            scope = scope.parent
        return None

    def visible(self):
        scope, names = self, set()
        while scope is not None:
            names.update(scope.names)
            scope = scope.parent
        return names


class Checker:
    def __init__(self, program: s.Program, reporter, memo=None) -> None:
        self.program = program
        self.memo = memo          # check_memo.CheckMemo of the language server, or None
        self.file = program.file
        self.report = reporter
        self.metamethods: dict[str, s.MetamethodDecl] = {}
        self.methods: dict[str, s.Method] = {}
        self.method: s.Method | None = None
        self.loops = 0            # loops around the statement being checked
        # id(expression) -> (operator levels it lowers to, levels of brackets among them)
        self.depths: dict[int, tuple[int, int]] = {}

    def error(self, node_or_pos: s.Node | s.Symbol, code: str, message: str,
              length: int | None = None, notes: Sequence[str] = (), col: int | None = None,
              line: int | None = None, fields: Mapping[str, object] | None = None) -> None:
        """Report `message` (of diagnostic code `code`, with `fields`) at the node."""
        line = line or node_or_pos.line
        col = col or node_or_pos.col
        if length is None:
            # an expression is underlined whole: `MoveForward("fast")` marks "fast"
            length = s.expression_length(node_or_pos) \
                if isinstance(node_or_pos, s.Expr) and col == node_or_pos.col else 1
        self.report.error(message, self.file, line, col, length, notes, code, fields)

    # ----- top level -----------------------------------------------------------

    def run(self) -> CheckedProgram:
        self._declare_metamethods()
        scripts = []
        seen_scripts: dict[str, s.Script] = {}
        for script in self.program.scripts:
            if script.name in seen_scripts:
                self.error(script, "E0205", f"script '{script.name}' is defined twice (first "
                                            f"at line {seen_scripts[script.name].line})",
                           len(script.name), col=script.name_col)
            seen_scripts.setdefault(script.name, script)
            scripts.append(self._script(script))
        return CheckedProgram(self.program, scripts, self.metamethods)

    def _declare_metamethods(self) -> None:
        for meta in self.program.metamethods:
            if not meta.name[0].isupper():
                self.error(meta, "E0208", f"metamethod '{meta.name}' must start with a capital "
                           "letter",
                           len(meta.name), col=meta.name_col,
                           notes=["metamethods start with a capital letter, user methods and "
                                  "variables with a lower-case letter"])
            if meta.name in self.metamethods:
                first = self.metamethods[meta.name]
                self.error(meta, "E0206", f"metamethod '{meta.name}' is declared twice (first "
                                          f"at line {first.line})", len(meta.name),
                           col=meta.name_col)
                continue
            self._check_params(meta.params)
            self.metamethods[meta.name] = meta

    def _check_params(self, params) -> None:
        seen = set()
        for param in params:
            if param.name in seen:
                self.error(param, "E0207", f"parameter '{param.name}' is declared twice",
                           len(param.name))
            seen.add(param.name)

    def _script(self, script: s.Script) -> CheckedScript:
        checked = CheckedScript(script)
        if not script.name[0].isupper():
            self.error(script, "E0209", f"script name '{script.name}' must start with a capital "
                       "letter",
                       len(script.name), col=script.name_col)
        global_scope = _Scope()
        for var in script.globals:
            self._naming(var, var.name, "variable", var.name_col)
            if var.name in global_scope.names:
                self._duplicate(var, var.name, global_scope.names[var.name], var.name_col)
                continue
            symbol = Symbol(var.name, var.type, "global", var.line, var.name_col) \
                if self.memo is None else self.memo.global_symbol(
                    script, var, lambda v=var: Symbol(v.name, v.type, "global", v.line,
                                                      v.name_col))
            if var.init is not None:
                # a global is initialised before the robot is set up, so only
                # constants are allowed (no calls, no other variables)
                self._expect(var.init, var.type, global_scope, f"initial value of '{var.name}'")
                try:
                    evaluate(var.init)
                except NotConstant:
                    self.error(var.init, "E0317", f"the initial value of global '{var.name}' "
                                                  "must be a constant",
                               notes=["assign other values in setup()"])
                except ConstantError:
                    pass  # already reported while checking the expression
            var.symbol = symbol
            global_scope.names[var.name] = symbol
            checked.globals.append(symbol)
        self.methods = {}
        misspelt = set()
        for method in script.methods:
            if self._special_in_another_case(method):
                misspelt.add(method.name.lower())
            else:
                self._naming(method, method.name, "method", method.name_col)
            if method.name in self.methods:
                self._duplicate(method, method.name, self.methods[method.name], method.name_col)
                continue
            if method.name in global_scope.names:
                self._duplicate(method, method.name, global_scope.names[method.name],
                                method.name_col)
                continue
            self.methods[method.name] = method
            if method.name in SPECIAL_METHODS and (method.return_type != VOID
                                                   or method.params):
                self.error(method, "E0211", f"'{method.name}' must be declared 'void "
                                   f"{method.name}()' ({SPECIAL_METHODS[method.name]})",
                           len(method.name), col=method.name_col)
        if "loop" not in self.methods and "loop" not in misspelt:
            # docs/language.md#original-forms: the first implementation accepted it
            self.report.warning(f"script '{script.name}' has no 'void loop()' method: after "
                                "its setup the robot idles", self.file, script.line,
                                script.name_col, len(script.name), code="W0201",
                                notes=["the robot runs its setup once and then calls loop() "
                                       "forever; without one it makes no call after setup"])
        checked.methods = dict(self.methods)
        env = None if self.memo is None else self.memo.environment(self.program, script)
        for method in script.methods:
            if self.methods.get(method.name) is not method:
                continue
            if self.memo is None:
                self._method(method, global_scope)
            elif not self.memo.replay(method, env, self.report, self._callee):
                first = len(self.report.diagnostics)
                self._method(method, global_scope)
                self.memo.record(method, env, self.report.diagnostics[first:])
        return checked

    def _callee(self, name):
        """What a call of `name` resolves to (as _call decides)."""
        return self.methods.get(name) or self.metamethods.get(name)

    def _special_in_another_case(self, method) -> bool:
        """`void Loop()`: a special method's name in another case, which the robot
        never calls; reported as such (an error when it breaks the naming rule too,
        else a warning). True when it was."""
        special = method.name.lower()
        if special not in SPECIAL_METHODS or method.name == special:
            return False
        notes = [f"did you mean '{special}'? names are case-sensitive, and only 'void "
                 f"{special}()' is special: {SPECIAL_METHODS[special]}"]
        message = f"'{method.name}' is not '{special}': the robot never calls it"
        # (the editor's quick fix renames it from the suggestion)
        fields = {"name": method.name, "suggestions": (special,)}
        if method.name[0].isupper():
            self.error(method, "E0212", message, len(method.name), notes=notes,
                       col=method.name_col, fields=fields)
        else:
            self.report.warning(message, self.file, method.line, method.name_col,
                                len(method.name), notes, code="W0202", fields=fields)
        return True

    def _naming(self, node, name, what, col) -> None:
        if not name[0].islower():
            self.error(node, "E0210", f"{what} name '{name}' must start with a lower-case letter",
                       len(name), col=col,
                       notes=["metamethods start with a capital letter, user methods and "
                              "variables with a lower-case letter"])

    def _duplicate(self, node, name, first, col) -> None:
        self.error(node, "E0204", f"'{name}' is already declared in this scope (first at line "
                                 f"{first.line})", len(name), col=col,
                   fields={"name": name, "first_line": first.line})

    # ----- methods and statements ------------------------------------------------

    def _method(self, method: s.Method, global_scope) -> None:
        self.method = method
        scope = _Scope(global_scope)
        for param in method.params:
            self._naming(param, param.name, "parameter", param.col + len(param.type) + 1)
            if param.name in scope.names:
                self.error(param, "E0207", f"parameter '{param.name}' is declared twice",
                           len(param.name))
                continue
            param.symbol = Symbol(param.name, param.type, "param", param.line, param.col)
            scope.names[param.name] = param.symbol
        # parameters and the body's top level share one scope, as in Java and C
        completes = self._statements(method.body.statements, scope)
        if method.return_type != VOID and completes:
            self.report.error(
                f"method '{method.name}' must return {article(method.return_type)} on every path",
                self.file, method.body.end_line, method.body.end_col,
                notes=[f"the end of '{method.name}' can be reached without a return"],
                code="E0314", fields={"method": method.name, "type": method.return_type})

    def _block(self, block, parent):
        return self._statements(block.statements, _Scope(parent))

    def _statements(self, statements, scope):
        """Check statements; True when the end of the list can be reached."""
        completes = True
        for statement in statements:
            if not self._statement(statement, scope):
                completes = False
        return completes

    def _statement(self, st, scope) -> bool:
        """Check one statement; False when it never completes normally."""
        if isinstance(st, s.VarDecl):
            self._naming(st, st.name, "variable", st.name_col)
            if st.init is not None:
                self._expect(st.init, st.type, scope, f"initial value of '{st.name}'")
            if st.name in scope.names:
                self._duplicate(st, st.name, scope.names[st.name], st.name_col)
            else:
                st.symbol = Symbol(st.name, st.type, "local", st.line, st.name_col)
                scope.names[st.name] = st.symbol
            return True
        if isinstance(st, s.Assign):
            st.symbol = self._variable(st, st.target, scope)
            value_type = self._expr(st.value, scope)
            if st.symbol is None or value_type is None:
                return True
            target_type = st.symbol.type
            if st.op == "=":
                if value_type != target_type:
                    self.error(st.value, "E0301", f"cannot assign {article(value_type)} to "
                                                  f"'{st.target}', which is "
                                                  f"{article(target_type)}",
                               fields={"expected": target_type, "actual": value_type})
            elif st.op == "+=" and target_type == STRING:
                if value_type not in (STRING, INT):
                    self.error(st.value, "E0302", f"cannot append {article(value_type)} to string "
                                                  f"'{st.target}'",
                               fields={"actual": value_type})
            elif target_type != INT or value_type != INT:
                self.error(st, "E0303", f"'{st.op}' needs an int variable and an int value, got "
                               f"{target_type} '{st.target}' and {value_type}", len(st.target))
            if st.op == "/=":
                self._check_divisor(st.value)
            return True
        if isinstance(st, s.Increment):
            st.symbol = self._variable(st, st.target, scope)
            if st.symbol is not None and st.symbol.type != INT:
                self.error(st, "E0304", f"'{st.op}' needs an int variable, but '{st.target}' is a "
                               f"{st.symbol.type}", len(st.target))
            return True
        if isinstance(st, s.CallStmt):
            self._call(st.call, scope, statement=True)
            return True
        if isinstance(st, s.Block):
            return self._block(st, scope)
        if isinstance(st, s.If):
            self._condition(st.condition, scope, "if")
            then = self._block(st.then, scope)
            if st.otherwise is None:
                return True
            otherwise = self._statement(st.otherwise, scope)
            return then or otherwise
        if isinstance(st, (s.While, s.For)):
            self.loops += 1
            if self.loops == MAX_LOOP_NESTING + 1:
                self.error(st, "E0319", f"loops nested more than {MAX_LOOP_NESTING} deep",
                           len("while" if isinstance(st, s.While) else "for"),
                           notes=["Python, the EV3's language, compiles at most 20 nested "
                                  "loops; move the inner loops into a method"])
            try:
                return self._loop(st, scope)
            finally:
                self.loops -= 1
        if isinstance(st, s.Return):
            self._return(st, scope)
            return False
        if isinstance(st, (s.Achieve, s.Observe)):
            # left only where the planning stage did not run (commonlang/planning,
            # which replaces them before the checks of a build): nothing to check here
            return False
        raise AssertionError(f"unknown statement {st!r}")

    def _loop(self, st, scope) -> bool:
        if isinstance(st, s.While):
            self._condition(st.condition, scope, "while")
            self._block(st.body, scope)
            return not self._always_true(st.condition)
        if isinstance(st, s.For):
            inner = _Scope(scope)
            if st.init is not None:
                self._statement(st.init, inner)
            if st.condition is not None:
                self._condition(st.condition, inner, "for")
            if st.step is not None:
                if isinstance(st.step, s.VarDecl):
                    self.error(st.step, "E0318", "the step of a for loop cannot declare a variable")
                self._statement(st.step, inner)
            self._block(st.body, inner)
            return st.condition is not None and not self._always_true(st.condition)
        raise AssertionError(f"not a loop: {st!r}")

    def _always_true(self, condition) -> bool:
        try:
            return evaluate(condition) is True
        except (NotConstant, ConstantError):
            return False

    def _return(self, st, scope) -> None:
        method = self.method
        assert method is not None           # (statements are checked inside a method)
        expected = method.return_type
        if st.value is None:
            if expected != VOID:
                self.error(st, "E0312", f"'{method.name}' must return {article(expected)}",
                           len("return"), fields={"type": expected})
            return
        if expected == VOID:
            self._expr(st.value, scope)
            self.error(st.value, "E0313", f"'{method.name}' is void and cannot return a "
                                      "value")
            return
        self._expect(st.value, expected, scope, f"return value of '{method.name}'")

    def _condition(self, expr, scope, keyword) -> None:
        actual = self._expr(expr, scope)
        if actual is not None and actual != BOOLEAN:
            self.error(expr, "E0305", f"the condition of '{keyword}' must be a boolean, not "
                                     f"{actual}", fields={"expected": BOOLEAN, "actual": actual})

    def _expect(self, expr, expected, scope, what) -> None:
        actual = self._expr(expr, scope)
        if actual is not None and actual != expected:
            self.error(expr, "E0306", f"the {what} must be {article(expected)}, not {actual}",
                       fields={"expected": expected, "actual": actual})

    def _variable(self, node, name, scope):
        symbol = scope.lookup(name)
        if symbol is None:
            close = _closest(name, scope.visible())
            hint = _did_you_mean(close)
            if name in self.methods or name in self.metamethods:
                hint, close = f"'{name}' is a method; call it as {name}(...)", []
            self.error(node, "E0201", f"unknown variable '{name}'", len(name),
                       notes=[hint] if hint else (),
                       fields={"name": name, "suggestions": close})
        return symbol

    # ----- expressions -----------------------------------------------------------

    def _expr(self, expr, scope):
        """Check an expression; sets and returns its type (None after an error)."""
        expr.type = self._expr_type(expr, scope)
        self._depth(expr)
        return expr.type

    def _depth(self, expr) -> None:
        """Record how deep `expr` is once lowered (its operands were checked first),
        and report the level that goes past MAX_EXPRESSION_DEPTH, once per chain."""
        children: Sequence[s.Expr]
        if isinstance(expr, s.Binary):
            children = (expr.left, expr.right)
        elif isinstance(expr, s.Unary):
            children = (expr.operand,)
        elif isinstance(expr, s.Call):
            children = expr.args
        else:
            children = ()
        folded = expr.type == INT and isinstance(expr.constant, tuple)
        # a leaf or a folded constant is 0 deep; each operator or call adds a level.
        # Separately, the levels the generated code writes in brackets although the
        # script needs none: calls, unary operators (`-(-(-x))`), divisions (a call
        # of colc's runtime) and comparisons (Python would chain `a == b == c`)
        inner = [self.depths.get(id(c), (0, 0)) for c in children]
        if folded:
            depth = brackets = 0
        else:
            depth = 1 + max((d for d, _ in inner), default=-1)
            bracketed = isinstance(expr, (s.Unary, s.Call)) or (
                isinstance(expr, s.Binary) and expr.op in _BRACKETED)
            brackets = int(bracketed) + max((b for _, b in inner), default=0)
        # keyed by id: the tree outlives the checker, so no id is reused meanwhile
        self.depths[id(expr)] = (depth, brackets)
        if brackets == MAX_BRACKETED + 1:
            line, col = (expr.op_line, expr.op_col) if isinstance(expr, s.Binary) \
                else (expr.line, expr.col)
            self.error(expr, "E0320", f"calls, unary operators, divisions and comparisons "
                                      f"nested more than {MAX_BRACKETED} deep", line=line,
                       col=col,
                       notes=["the generated code brackets each of them, and Python, the "
                              "EV3's language, refuses 200 nested brackets; split the "
                              "expression with local variables"])
        if depth == MAX_EXPRESSION_DEPTH + 1:
            line, col = (expr.op_line, expr.op_col) if isinstance(expr, s.Binary) \
                else (expr.line, expr.col)
            self.error(expr, "E0321", f"expression more than {MAX_EXPRESSION_DEPTH} operators deep",
                       line=line, col=col,
                       notes=["Python, the EV3's language, cannot compile expressions a few "
                              "thousand levels deep; split it with local variables"])

    def _expr_type(self, expr, scope):
        if isinstance(expr, s.IntLiteral):
            return INT
        if isinstance(expr, s.BoolLiteral):
            return BOOLEAN
        if isinstance(expr, s.StringLiteral):
            return STRING
        if isinstance(expr, s.VarRef):
            expr.symbol = self._variable(expr, expr.name, scope)
            return expr.symbol.type if expr.symbol else None
        if isinstance(expr, s.Call):
            return self._call(expr, scope, statement=False)
        if isinstance(expr, s.Unary):
            operand = self._expr(expr.operand, scope)
            if operand is None:
                return None
            wanted = INT if expr.op == "-" else BOOLEAN
            if operand != wanted:
                self.error(expr, "E0308", f"unary '{expr.op}' needs {article(wanted)} operand, "
                                          f"not {operand}",
                           fields={"expected": wanted, "actual": operand})
                return None
            return self._fold_check(expr, wanted)
        if isinstance(expr, s.Binary):
            return self._binary(expr, scope)
        if isinstance(expr, s.AchieveExpr):
            # as the statement: left only where planning did not run (its facts are
            # planning's to check); whether the goal holds
            return BOOLEAN
        raise AssertionError(f"unknown expression {expr!r}")

    def _binary(self, expr, scope):
        left = self._expr(expr.left, scope)
        right = self._expr(expr.right, scope)
        if left is None or right is None:
            return None
        op = expr.op
        result = None
        if op in LOGICAL:
            result = BOOLEAN if left == right == BOOLEAN else None
        elif op in EQUALITY:
            result = BOOLEAN if left == right else None
        elif op in RELATIONAL:
            result = BOOLEAN if left == right == INT else None
        elif op == "+":
            if left == right == INT:
                result = INT
            elif STRING in (left, right) and {left, right} <= {STRING, INT}:
                result = STRING
        elif op in ARITHMETIC:
            result = INT if left == right == INT else None
        if result is None:
            shown = {"&&": "&&", "||": "||"}.get(op, op)
            if op == "+" and BOOLEAN in (left, right) and STRING in (left, right):
                note = ["a boolean cannot be joined to a string; use if/else to pick a text"]
            else:
                note = []
            self.error(expr, "E0307", f"operator '{shown}' cannot be applied to {left} and "
                                      f"{right}", len(op), col=expr.op_col, line=expr.op_line,
                       notes=note, fields={"operator": op, "left": left, "right": right})
            return None
        if op in ("/", "%"):
            self._check_divisor(expr.right)
        return self._fold_check(expr, result)

    def _check_divisor(self, divisor) -> None:
        try:
            if evaluate(divisor) == 0:
                self.error(divisor, "E0315", "division by zero")
        except (NotConstant, ConstantError):
            pass

    def _fold_check(self, expr, result_type):
        """Report an overflowing constant int expression (once, at its outermost node)."""
        if result_type == INT:
            try:
                evaluate(expr)
            except ConstantError as exc:
                # division by zero is reported at the divisor by _check_divisor
                if exc.node is expr and exc.overflow:
                    if isinstance(expr, s.Binary):
                        self.error(expr, "E0316", str(exc), len(expr.op),
                                   line=expr.op_line, col=expr.op_col)
                    else:
                        self.error(expr, "E0316", str(exc))
            except NotConstant:
                pass
        return result_type

    def _call(self, call, scope, statement):
        name = call.name
        arg_types = [self._expr(a, scope) for a in call.args]
        if name in self.methods:
            callee = self.methods[name]
            params = [p.type for p in callee.params]
            return_type = callee.return_type
            what = f"method '{name}'"
        elif name in self.metamethods:
            callee = self.metamethods[name]
            params = [p.type for p in callee.params]
            return_type = callee.return_type
            what = f"metamethod '{name}'"
        else:
            if name[0].isupper():
                close = _closest(name, list(self.metamethods) + list(self.methods))
                self.error(call, "E0202", f"unknown metamethod '{name}'", len(name),
                           notes=[_did_you_mean(close)] if close else
                           [f"{DECLARE_NOTE} meta void {name}(...);"],
                           fields={"name": name, "suggestions": close})
            else:
                close = _closest(name, list(self.methods) + list(self.metamethods))
                self.error(call, "E0203", f"unknown method '{name}'", len(name),
                           notes=[_did_you_mean(close)] if close else (),
                           fields={"name": name, "suggestions": close})
            return None
        call.callee = callee
        if len(arg_types) != len(params):
            self.error(call, "E0310", f"{what} takes {len(params)} argument"
                             f"{'s' if len(params) != 1 else ''} but {len(arg_types)} "
                             f"{'were' if len(arg_types) != 1 else 'was'} given", len(name),
                       notes=[f"declared as {s.signature_text(return_type, name, params)}"])
        else:
            for index, (arg, actual, wanted) in enumerate(zip(call.args, arg_types, params), 1):
                if actual is not None and actual != wanted:
                    self.error(arg, "E0309", f"argument {index} of {what} must be "
                                             f"{article(wanted)}, not {actual}",
                               notes=[f"declared as {s.signature_text(return_type, name, params)}"],
                               fields={"expected": wanted, "actual": actual, "index": index})
        if return_type == VOID and not statement:
            self.error(call, "E0311", f"{what} returns no value (void) and cannot be used in an "
                             "expression", len(name))
            return None
        return return_type


def check(program: s.Program, reporter: Reporter, memo: CheckMemo | None = None
          ) -> CheckedProgram:
    """Run every check (docs/language.md#diagnostics) that needs only the .commonlang
    file. `memo` (check_memo.CheckMemo) reuses what the methods unchanged since the
    last check of the same document gave."""
    if memo is None:
        return Checker(program, reporter).run()
    memo.begin()
    checked = Checker(program, reporter, memo).run()
    memo.end()
    return checked
