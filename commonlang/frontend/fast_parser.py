"""The fast path of parsing: .commonlang text -> syntax tree, by hand.

grammar/commonlang.tx stays the definition of the language; this module is a
recursive-descent reading of that same grammar over a token list, which builds the
syntax tree directly instead of a textX model first (5-10x faster, far less memory).
It only ever answers "here is the tree" or "not mine": on anything it does not
accept it gives up (NotAccepted), and parser.py parses the file again with textX,
which then reports the syntax error exactly as before, or — if the two ever
disagree — builds the tree the grammar defines. tests/test_fast_parser.py checks
that both accept the same programs and build the same trees, over the golden
examples, the error corpus and generated programs.

Literals (escapes, int range) and positions go through parser.py's _TreeBuilder, so
there is one definition of what a literal means.
"""

from __future__ import annotations

from collections.abc import Callable, Container
from typing import TypeVar

from commonlang.frontend import lexicon
from commonlang.frontend import syntax as s
from commonlang.frontend.expressions import BINARY_PRECEDENCE, fold_precedence

KEYWORDS = frozenset(lexicon.RESERVED)
# what the scanner finds that the fast path never reads past (textX decides, or the
# lexical check of parser.py reports the character)
_REFUSED = frozenset({"open_comment", "open_string", "other"})
VARIABLE_TYPES = frozenset({"int", "boolean", "string"})
RETURN_TYPES = VARIABLE_TYPES | {"void"}
ASSIGNMENTS = frozenset(lexicon.ASSIGNMENT_OPERATORS)


class NotAccepted(Exception):
    """The fast path does not accept the text; the textX parser decides."""


class Token:
    """One token: its kind ('name', 'keyword', 'number', 'string', 'symbol', 'end'), its
    text and where it starts (named as textX names it, for _TreeBuilder.pos)."""

    __slots__ = ("_tx_position", "kind", "text")

    def __init__(self, kind: str, text: str, offset: int) -> None:
        self.kind, self.text, self._tx_position = kind, text, offset


def tokens(text: str) -> list[Token]:
    """The tokens of a text (lexicon.SCANNER's, whitespace and comments left out)
    and an 'end' token; NotAccepted at the first text that is no token."""
    out: list[Token] = []
    append, keywords, refused = out.append, KEYWORDS, _REFUSED
    # (a scanner object matches where its last match ended: the fastest loop re has)
    # (Pattern.scanner is CPython's own, undocumented, and so not in typeshed)
    for found in iter(lexicon.SCANNER.scanner(text).match, None):  # type: ignore[attr-defined]
        kind = found.lastgroup
        if kind == "word":
            word = found.group()
            append(Token("keyword" if word in keywords else "name", word, found.start()))
        elif kind != "space" and kind != "comment":
            if kind in refused:
                raise NotAccepted(found.start())
            append(Token(kind, found.group(), found.start()))
    out.append(Token("end", "", len(text)))
    return out


# what one element of a comma list is (listed's `item`)
_Item = TypeVar("_Item")
# a comma list with an element left out: whether it starts with an element, (offset
# of each comma, whether an element follows it), (start, end) offsets of each element
Irregular = tuple[bool, list[tuple[int, bool]], list[tuple[int, int]]]


class FastParser:
    """Recursive descent over the tokens of one file, mirroring the grammar's rules."""

    def __init__(self, source, builder) -> None:
        self.source = source
        self.builder = builder          # parser._TreeBuilder: literals and positions
        self.toks = tokens(source.text)
        self.i = 0

    # ----- tokens -------------------------------------------------------------------

    def peek(self, ahead: int = 0) -> Token:
        return self.toks[min(self.i + ahead, len(self.toks) - 1)]

    def next(self) -> Token:
        token = self.toks[self.i]
        self.i += 1
        return token

    def at(self, text: str) -> bool:
        token = self.toks[self.i]
        return token.text == text and token.kind in ("symbol", "keyword")

    def expect(self, text: str) -> Token:
        if not self.at(text):
            raise NotAccepted(self.peek()._tx_position)
        return self.next()

    def name(self) -> Token:
        token = self.toks[self.i]
        if token.kind != "name":
            raise NotAccepted(token._tx_position)
        self.i += 1
        return token

    def type_word(self, allowed: Container[str]) -> Token:
        token = self.toks[self.i]
        if token.kind != "keyword" or token.text not in allowed:
            raise NotAccepted(token._tx_position)
        self.i += 1
        return token

    def pos(self, token: Token) -> tuple[int, int]:
        return self.source.position(token._tx_position)

    def col(self, token: Token) -> int:
        return self.source.position(token._tx_position)[1]

    def listed(self, item: Callable[[], _Item]) -> tuple[list[_Item], Irregular | None]:
        """`item? (',' item?)*` and the closing ')' (grammar: ParameterList,
        ArgumentList) -> (items, None) when no element is left out, else (items,
        (whether the list starts with an item, [(offset of a comma, whether an item
        follows it)], [(start, end) offsets of each item])) for the warnings."""
        toks = self.toks
        items, commas, spans = [], [], []
        first = not self.at(",") and not self.at(")")
        if first:
            start = toks[self.i]._tx_position
            items.append(item())
            last = toks[self.i - 1]
            spans.append((start, last._tx_position + len(last.text)))
        regular = first or not self.at(",")
        while self.at(","):
            comma = self.next()
            follows = not self.at(",") and not self.at(")")
            if follows:
                start = toks[self.i]._tx_position
                items.append(item())
                last = toks[self.i - 1]
                spans.append((start, last._tx_position + len(last.text)))
            else:
                regular = False
            commas.append((comma._tx_position, follows))
        self.expect(")")
        return items, None if regular else (first, commas, spans)

    def params(self, declared: str, name: str) -> list[s.Param]:
        """A parameter list after its '(', warned about as parser.py does."""
        params, irregular = self.listed(self.param)
        if irregular:
            first, commas, _ = irregular
            builder = self.builder
            builder.warn_extra_commas(first, commas, "parameter", name, lambda: (
                builder.declaration_reading(declared, name, params)))
        return params

    def arguments(self, name: str) -> list[s.Expr]:
        """An argument list after its '(', warned about as parser.py does."""
        args, irregular = self.listed(self.expression)
        if irregular:
            first, commas, spans = irregular
            self.builder.warn_extra_commas(first, commas, "argument", name, lambda: (
                self.builder.call_reading(name, spans)))
        return args

    # ----- program --------------------------------------------------------------------

    def program(self) -> s.Program:
        self.builder.lexical_warnings()     # first, as _TreeBuilder.program has them
        scripts = []
        while self.at("script"):
            scripts.append(self.script())
        self.expect("metamethodscollection")
        self.expect("{")
        metas = []
        while self.at("meta"):
            metas.append(self.metamethod())
        self.expect("}")
        if self.peek().kind != "end":
            raise NotAccepted(self.peek()._tx_position)
        return s.Program(1, 1, self.source.path, scripts, metas)

    def script(self) -> s.Script:
        start = self.expect("script")
        name = self.name()
        self.expect("targets")
        targets = [self.target_pair()]
        while self.at(","):
            self.next()
            targets.append(self.target_pair())
        self.expect("{")
        globals_: list[s.GlobalVar] = []
        methods: list[s.Method] = []
        worlds: list[s.World] = []
        while not self.at("}"):
            if self.at_word("world") and self.peek(1).text == "{" and \
                    self.peek(1).kind == "symbol":
                worlds.append(self.world())
                continue
            self.member(globals_, methods)
        self.next()
        line, col = self.pos(start)
        return s.Script(line, col, name.text, targets, globals_, methods, self.col(name),
                        worlds)

    def at_word(self, word: str) -> bool:
        """The next token is `word` read as a name: the words of goals and tasks
        (world, achieve, observe) are no keywords, only where they start a form."""
        token = self.toks[self.i]
        return token.kind == "name" and token.text == word

    # grammar: World, WorldEntry, WorldObjects, InitialFact
    def world(self) -> s.World:
        start = self.next()
        self.expect("{")
        objects, facts, topics = [], [], []
        while not self.at("}"):
            if self.at_word("goals") and self.peek(1).text == "from" and \
                    self.peek(2).kind in ("number", "string", "keyword") and \
                    (self.peek(2).kind != "keyword" or self.peek(2).text in ("true", "false")):
                # grammar: GoalTopic (tried first, as in the grammar)
                goals = self.next()
                self.next()
                literal = self.next()
                self.expect(";")
                line, col = self.pos(goals)
                tline, tcol = self.pos(literal)
                topics.append(s.GoalTopic(line, col,
                                          self.builder._literal(literal.text, tline, tcol)))
            elif self.peek(1).kind == "name":
                kind = self.name()
                names = [self.name()]
                while self.at(","):
                    self.next()
                    names.append(self.name())
                self.expect(";")
                line, col = self.pos(kind)
                objects.append(s.WorldObjects(line, col, kind.text, [n.text for n in names],
                                              [self.col(n) for n in names]))
            else:
                facts.append(self.fact())
                self.expect(";")
        self.next()
        line, col = self.pos(start)
        return s.World(line, col, objects, facts, topics)

    # grammar: Fact
    def fact(self) -> s.Fact:
        name = self.name()
        self.expect("(")
        args = []
        if not self.at(")"):
            args.append(self.name())
            while self.at(","):
                self.next()
                args.append(self.name())
        self.expect(")")
        line, col = self.pos(name)
        return s.Fact(line, col, name.text, [a.text for a in args], [self.col(a) for a in args])

    # grammar: AchieveStatement, ObserveStatement (after SimpleStatement did not match)
    def goal_statement(self) -> s.Achieve | s.Observe:
        start = self.next()
        line, col = self.pos(start)
        if start.text == "achieve":
            facts = [self.fact()]
            while self.at("&&"):
                self.next()
                facts.append(self.fact())
            self.expect(";")
            return s.Achieve(line, col, facts)
        holds = True
        if self.at("!"):
            self.next()
            holds = False
        fact = self.fact()
        self.expect(";")
        return s.Observe(line, col, fact, holds)

    def target_pair(self) -> s.TargetPair:
        start = self.expect("(")
        kind = self.name()
        self.expect(",")
        config = self.name()
        self.expect(")")
        line, col = self.pos(start)
        return s.TargetPair(line, col, kind.text, config.text, self.col(kind),
                            self.col(config))

    def member(self, globals_: list[s.GlobalVar], methods: list[s.Method]) -> None:
        start = self.type_word(RETURN_TYPES)
        name = self.name()
        line, col = self.pos(start)
        if self.at("("):
            self.next()
            params = self.params(start.text, name.text)
            methods.append(s.Method(line, col, start.text, name.text, params, self.block(),
                                    self.col(name)))
            return
        if start.text == "void":
            raise NotAccepted(start._tx_position)
        initial = None
        if self.at("="):
            self.next()
            initial = self.expression()
        self.expect(";")
        globals_.append(s.GlobalVar(line, col, start.text, name.text, initial, self.col(name)))

    def metamethod(self) -> s.MetamethodDecl:
        start = self.expect("meta")
        kind = self.type_word(RETURN_TYPES)
        name = self.name()
        self.expect("(")
        params = self.params("meta " + kind.text, name.text)
        self.expect(";")
        line, col = self.pos(start)
        return s.MetamethodDecl(line, col, kind.text, name.text, params, self.col(name))

    def param(self) -> s.Param:
        kind = self.type_word(VARIABLE_TYPES)
        name = self.name()
        line, col = self.pos(kind)
        return s.Param(line, col, kind.text, name.text)

    # ----- statements -----------------------------------------------------------------

    def block(self) -> s.Block:
        start = self.expect("{")
        statements = []
        while not self.at("}"):
            statements.append(self.statement())
        end = self.next()
        line, col = self.pos(start)
        end_line, end_col = self.pos(end)
        return s.Block(line, col, statements, end_line, end_col)

    def statement(self) -> s.Node:
        token = self.peek()
        if token.kind == "keyword":
            word = token.text
            if word == "if":
                return self.if_statement()
            if word == "while":
                return self.while_statement()
            if word == "for":
                return self.for_statement()
            if word == "return":
                self.next()
                value = None if self.at(";") else self.expression()
                self.expect(";")
                line, col = self.pos(token)
                return s.Return(line, col, value)
        elif token.kind == "symbol" and token.text == "{":
            return self.block()
        elif token.kind == "name" and token.text in ("achieve", "observe"):
            after = self.peek(1)
            # a name after the word (or '!' after observe) starts the goal form; any
            # other token leaves the word to be a plain name, as in the grammar
            if after.kind == "name" or (token.text == "observe" and after.text == "!"
                                        and after.kind == "symbol"):
                return self.goal_statement()
        simple = self.simple_statement()
        self.expect(";")
        return simple

    def simple_statement(self) -> s.VarDecl | s.Increment | s.Assign | s.CallStmt:
        token = self.peek()
        line, col = self.pos(token)
        if token.kind == "keyword":
            kind = self.type_word(VARIABLE_TYPES)
            name = self.name()
            initial = None
            if self.at("="):
                self.next()
                initial = self.expression()
            return s.VarDecl(line, col, kind.text, name.text, initial, self.col(name))
        target = self.name().text
        operator = self.peek()
        if operator.kind == "symbol" and operator.text in ("++", "--"):
            self.next()
            return s.Increment(line, col, target, operator.text)
        if operator.kind == "symbol" and operator.text in ASSIGNMENTS:
            self.next()
            return s.Assign(line, col, target, operator.text, self.expression())
        self.expect("(")
        arguments = self.arguments(target)
        return s.CallStmt(line, col, s.Call(line, col, target, arguments))

    def if_statement(self) -> s.If:
        start = self.expect("if")
        self.expect("(")
        condition = self.expression()
        self.expect(")")
        then = self.block()
        otherwise = None
        if self.at("else"):
            self.next()
            otherwise = self.else_branch()
        line, col = self.pos(start)
        return s.If(line, col, condition, then, otherwise)

    def else_branch(self) -> s.If | s.Block:
        """`else` and any one statement; one that is neither an `if` nor a block is
        read as that statement in braces (as parser.py does, docs/language.md#statements).
        As in the first implementation's grammar, a simple statement or a `return` with
        a value may leave out its ';' there (the grammar's ElseStatement)."""
        if self.at("if"):
            return self.if_statement()
        if self.at("{"):
            return self.block()
        statement, last = self.else_statement()
        end_line, end_col = self.source.position(last._tx_position + len(last.text) - 1)
        return s.Block(statement.line, statement.col, [statement], end_line, end_col)

    def else_statement(self) -> tuple[s.Node, Token]:
        """The statement after `else` and its last token (a ';' is not part of a simple
        statement), with the ';' optional where the grammar's ElseStatement has it so."""
        token = self.peek()
        structured = token.kind == "keyword" and token.text in ("while", "for")
        goal = (token.kind == "name" and token.text in ("achieve", "observe")
                and (self.peek(1).kind == "name"
                     or (token.text == "observe" and self.peek(1).text == "!")))
        if structured or goal:
            statement = self.statement()
            return statement, self.toks[self.i - 1]
        if token.kind == "keyword" and token.text == "return":
            self.next()
            if self.at(";"):
                self.next()
                line, col = self.pos(token)
                return s.Return(line, col, None), self.toks[self.i - 1]
            value = self.expression()
            if self.at(";"):
                self.next()
            line, col = self.pos(token)
            return s.Return(line, col, value), self.toks[self.i - 1]
        statement = self.simple_statement()
        last = self.toks[self.i - 1]
        if self.at(";"):
            self.next()
        return statement, last

    def while_statement(self) -> s.While:
        start = self.expect("while")
        self.expect("(")
        condition = self.expression()
        self.expect(")")
        line, col = self.pos(start)
        return s.While(line, col, condition, self.block())

    def for_statement(self) -> s.For:
        start = self.expect("for")
        self.expect("(")
        init = None if self.at(";") else self.simple_statement()
        self.expect(";")
        condition = None if self.at(";") else self.expression()
        self.expect(";")
        step = None if self.at(")") else self.simple_statement()
        self.expect(")")
        line, col = self.pos(start)
        return s.For(line, col, init, condition, step, self.block())

    # ----- expressions ----------------------------------------------------------------

    def expression(self) -> s.Expr:
        operands = [self.unary()]
        operators = []
        while True:
            token = self.toks[self.i]
            if token.kind != "symbol" or token.text not in BINARY_PRECEDENCE:
                break
            self.i += 1
            operators.append((token.text, token))
            operands.append(self.unary())
        if len(operands) == 1:
            return operands[0]
        return fold_precedence(operands, operators, self.builder._binary)

    def unary(self) -> s.Expr:
        token = self.toks[self.i]
        if token.kind == "symbol":
            if token.text == "--":
                # '--x' in an operand is two minus signs, as the grammar reads it
                self.toks[self.i:self.i + 1] = [Token("symbol", "-", token._tx_position),
                                                Token("symbol", "-", token._tx_position + 1)]
                token = self.toks[self.i]
            if token.text in ("-", "!"):
                self.i += 1
                line, col = self.pos(token)
                operand = self.toks[self.i]
                if token.text == "-" and operand.kind == "number":
                    # `-2147483648` is a valid int although 2147483648 alone is not
                    self.i += 1
                    return self.builder._integer(operand.text, line, col, negative=True)
                return s.Unary(line, col, token.text, self.unary())
            if token.text == "(":
                self.i += 1
                inner = self.expression()
                self.expect(")")
                return inner
            raise NotAccepted(token._tx_position)
        self.i += 1
        line, col = self.pos(token)
        if token.kind in ("number", "string"):
            return self.builder._literal(token.text, line, col)
        if token.kind == "keyword" and token.text in ("true", "false"):
            return self.builder._literal(token.text, line, col)
        if token.kind != "name":
            raise NotAccepted(token._tx_position)
        if token.text == "achieve":
            # grammar: AchieveExpression, tried before Reference: the word with at
            # least one fact after it (else `achieve` is a name)
            facts = self.facts_joined()
            if facts:
                return s.AchieveExpr(line, col, facts)
        if self.at("("):
            self.i += 1
            arguments = self.arguments(token.text)
            return s.Call(line, col, token.text, arguments)
        return s.VarRef(line, col, token.text)

    def facts_joined(self) -> list:
        """Fact['&&'] as PEG reads it: facts while `&& fact` follows; a `&&` with no
        fact after it is left for the expression."""
        facts: list[s.Fact] = []
        while True:
            mark = self.i
            if facts:
                if not self.at("&&"):
                    return facts
                self.i += 1
            fact = self.maybe_fact()
            if fact is None:
                self.i = mark
                return facts
            facts.append(fact)

    def maybe_fact(self) -> s.Fact | None:
        """A Fact at the next token, or None (nothing consumed)."""
        def symbol(ahead, text):
            token = self.peek(ahead)
            return token.kind == "symbol" and token.text == text

        if self.peek().kind != "name" or not symbol(1, "("):
            return None
        ahead = 2
        if self.peek(ahead).kind == "name":
            ahead += 1
            while symbol(ahead, ",") and self.peek(ahead + 1).kind == "name":
                ahead += 2
        if not symbol(ahead, ")"):
            return None
        return self.fact()


def parse_fast(source, builder) -> s.Program:
    """The syntax tree of `source`, or NotAccepted."""
    return FastParser(source, builder).program()
