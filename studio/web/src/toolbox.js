// The palette: the language's blocks, and the robot blocks generated from the
// robot libraries the server read (commonlang/studio/palette.py): one block per
// metamethod, its inputs typed, its docs as tooltip, marked when a robot the script
// targets lacks it. Grouped by what blocks do (Program, Move, Sense, Messages, Do,
// Goals, Logic, Values, My methods: the server puts each metamethod in its group),
// with a search over every group that shows what it finds first.
import { COLOURS } from './blocks.js';

const DEFAULT_VALUE = { int: { type: 'cl_int', fields: { NUM: 100 } }, boolean: { type: 'cl_bool', fields: { VALUE: 'true' } },
  string: { type: 'cl_string', fields: { TEXT: 'hello' } } };

function block(type, rest = {}) { return { kind: 'block', type, ...rest }; }

function callEntry(name, params, returns, meta) {
  const inputs = {};
  params.forEach(([type], i) => { if (DEFAULT_VALUE[type]) inputs[`ARG${i}`] = { shadow: DEFAULT_VALUE[type] }; });
  const isStatement = !returns || returns === 'void';
  return block(isStatement ? 'cl_call_stmt' : 'cl_call', { extraState: { name, params, returns: returns || 'void', meta }, inputs });
}

// The world block, an objects line for each object type and a fact block for each
// fact the robot kinds declare (its arguments named by their types, to be replaced
// by the world's objects), achieve and observe.
function goalBlocks(facts) {
  const types = [...new Set(facts.flatMap((f) => f.types))];
  const fact = (f) => ({ NAME: f.name, ARGS: f.types.join(', ') });
  const first = facts.find((f) => f.types.length) || { name: 'at', types: ['room'] };
  const firstFact = { block: { type: 'cl_fact', fields: fact(first) } };
  return [
    block('cl_world', { inputs: { ENTRIES: { block: { type: 'cl_objects', fields: { TYPE: 'room', NAMES: 'hall, kitchen' },
      next: { block: { type: 'cl_world_fact', fields: { NAME: 'at', ARGS: 'hall' } } } } } } }),
    ...(types.length ? types : ['room']).map((t) => block('cl_objects', { fields: { TYPE: t, NAMES: `${t}1, ${t}2` } })),
    ...facts.map((f) => block('cl_world_fact', { fields: fact(f) })),
    block('cl_achieve', { inputs: { FACT0: firstFact } }),
    block('cl_achieve', { extraState: { facts: 2 }, inputs: { FACT0: firstFact } }),
    block('cl_observe', { inputs: { FACT: firstFact } }),
    block('cl_observe', { fields: { HOLDS: 'false' }, inputs: { FACT: firstFact } }),
    ...facts.map((f) => block('cl_fact', { fields: fact(f) })),
  ];
}

// Words a search finds a language block by, beside its type's name.
const WORDS = {
  cl_script: 'script program start targets', cl_target: 'robot target pair configuration',
  cl_method: 'method function loop setup define', cl_global: 'variable global number count',
  cl_metamethods: 'metamethodscollection declarations', cl_meta_decl: 'meta declaration metamethod',
  cl_comment: 'comment note', cl_if: 'if else condition when', cl_while: 'while loop repeat',
  cl_for: 'for loop repeat count times', cl_var: 'variable declare int', cl_assign: 'set assign variable =',
  cl_incr: 'increment decrement ++ -- add one', cl_return: 'return result', cl_block: 'block braces group',
  cl_int: 'number int integer', cl_bool: 'true false boolean', cl_string: 'text string word',
  cl_var_ref: 'variable value get', cl_arith: 'arithmetic plus minus times divide + - * /',
  cl_neg: 'negative minus', cl_concat: 'join text concat +', cl_compare: 'compare less greater < > <= >=',
  cl_equal: 'equal == != same', cl_logic: 'and or && ||', cl_not: 'not !',
  cl_world: 'world goals objects facts', cl_objects: 'objects world', cl_world_fact: 'fact world initial',
  cl_achieve: 'achieve goal plan', cl_observe: 'observe watch fact', cl_fact: 'fact goal',
};

// the words of a palette entry: its block's words, its name and fields split at
// capitals (TurnLeft: turn, left), its docs; a search word finds the words it begins
function searchWords(entry) {
  const state = entry.extraState || {};
  // a declaration is found by what it is, not by the metamethod it declares (the
  // robot block is the one to use: dragged in, it is declared by itself)
  const fields = entry.type === 'cl_meta_decl' ? '' : Object.values(entry.fields || {}).join(' ');
  const text = `${WORDS[entry.type] || ''} ${state.name || ''} ${fields} ${entry.doc || ''}`;
  return text.replace(/([a-z])([A-Z])/g, '$1 $2').toLowerCase().split(/[^a-z0-9_+\-*/<>=!&|]+/).filter(Boolean);
}

const ROBOT_GROUPS = [['Move', 'move'], ['Sense', 'sense'], ['Messages', 'message'], ['Do', 'robot']];

export function toolbox(palette, robots, methods, search = '') {
  palette = palette || { metamethods: [], configurations: {} };
  const configurations = Object.entries(palette.configurations || {});
  const lacking = (name) => robots.filter((r) => r.found && !r.implements.includes(name)).map((r) => r.config);
  const robotEntry = (m) => ({ ...callEntry(m.name, m.params, m.returns, true),
    doc: m.docs.map((d) => d.doc).join(' ') });
  const groups = ROBOT_GROUPS.map(([name, colour]) => {
    const members = palette.metamethods.filter((m) => (m.group || 'Do') === name);
    const marked = members.filter((m) => lacking(m.name).length).length;
    return { kind: 'category', name, colour: COLOURS[colour] || COLOURS.robot, contents: [
      ...(marked ? [{ kind: 'label', text: `lighter: a robot of the script lacks it (${marked})` }] : []),
      ...members.map(robotEntry),
      ...(members.length ? [] : [{ kind: 'label', text: 'no robot of this folder has such blocks' }])] };
  });
  const contents = [
    { kind: 'category', name: 'Program', colour: COLOURS.program, contents: [
      block('cl_script'),
      ...configurations.map(([config, kind]) => block('cl_target', { fields: { KIND: kind, CONFIG: config } })),
      block('cl_method', { fields: { TYPE: 'void', NAME: 'loop', PARAMS: '' } }),
      block('cl_method', { fields: { TYPE: 'void', NAME: 'setup', PARAMS: '' } }),
      block('cl_method', { fields: { TYPE: 'int', NAME: 'helper', PARAMS: 'int n' } }),
      block('cl_global', { fields: { TYPE: 'int', NAME: 'count' }, inputs: { INIT: { shadow: { type: 'cl_int', fields: { NUM: 0 } } } } }),
      block('cl_metamethods'),
      ...palette.metamethods.map((m) => block('cl_meta_decl', { fields: { TYPE: m.returns, NAME: m.name,
        PARAMS: m.params.map(([t, n]) => `${t} ${n}`).join(', ') } })),
      block('cl_comment'),
    ] },
    ...groups,
    { kind: 'category', name: 'Goals', colour: COLOURS.goal, contents: goalBlocks(palette.facts || []) },
    { kind: 'category', name: 'Logic', colour: COLOURS.control, contents: [
      block('cl_if'), block('cl_if', { extraState: { elseif: 0, else: true } }),
      block('cl_if', { extraState: { elseif: 1, else: true } }),
      block('cl_while'),
      block('cl_for', { inputs: {
        INIT: { block: { type: 'cl_var', fields: { TYPE: 'int', NAME: 'i' }, inputs: { INIT: { shadow: { type: 'cl_int', fields: { NUM: 0 } } } } } },
        COND: { block: { type: 'cl_compare', fields: { OP: '<' }, inputs: {
          A: { block: { type: 'cl_var_ref', fields: { NAME: 'i' }, extraState: { type: 'int' } } },
          B: { shadow: { type: 'cl_int', fields: { NUM: 4 } } } } } },
        STEP: { block: { type: 'cl_incr', fields: { NAME: 'i', OP: '++' } } } } }),
      block('cl_compare'), block('cl_equal'), block('cl_logic'), block('cl_not'), block('cl_bool'),
      block('cl_return'), block('cl_block'), block('cl_comment'),
    ] },
    { kind: 'category', name: 'Values', colour: COLOURS.value, contents: [
      block('cl_int', { fields: { NUM: 0 } }), block('cl_string'),
      block('cl_var', { fields: { TYPE: 'int', NAME: 'x' }, inputs: { INIT: { shadow: { type: 'cl_int', fields: { NUM: 0 } } } } }),
      block('cl_assign'), block('cl_incr'),
      block('cl_var_ref', { extraState: { type: 'int' } }), block('cl_var_ref', { extraState: { type: 'boolean' }, fields: { NAME: 'done' } }),
      block('cl_arith'), block('cl_neg'), block('cl_concat'),
    ] },
    { kind: 'category', name: 'My methods', colour: COLOURS.user, contents: methods.length
      ? methods.map((m) => callEntry(m.name, m.params, m.returns, false))
      : [{ kind: 'label', text: 'the script\'s user methods appear here' }] },
  ];
  const words = search.trim().toLowerCase().split(/\s+/).filter(Boolean);
  if (words.length) {
    const seen = new Set();
    const found = contents.flatMap((c) => c.contents).filter((entry) => {
      if (entry.kind !== 'block') return false;
      const own = searchWords(entry);
      const key = JSON.stringify(entry);
      if (!words.every((w) => own.some((o) => o.startsWith(w))) || seen.has(key)) return false;
      seen.add(key);
      return true;
    });
    contents.unshift({ kind: 'category', name: 'Found', colour: '#444444', toolboxitemid: 'found', contents: found.length
      ? [{ kind: 'label', text: `${found.length} block(s) for “${search.trim()}”` }, ...found]
      : [{ kind: 'label', text: `no block for “${search.trim()}”` }] });
  }
  // (`doc` is only for the search: Blockly takes no unknown keys)
  for (const c of contents) c.contents = c.contents.map(({ doc, ...entry }) => entry);
  return { kind: 'categoryToolbox', contents };
}
