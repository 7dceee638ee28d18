// The palette: the language's blocks, and the robot blocks generated from the
// robot libraries the server read (commonlang/studio/palette.py): one block per
// metamethod, its inputs typed, its docs as tooltip, marked when a robot the script
// targets lacks it.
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

export function toolbox(palette, robots, methods) {
  palette = palette || { metamethods: [], configurations: {} };
  const configurations = Object.entries(palette.configurations || {});
  const lacking = (name) => robots.filter((r) => r.found && !r.implements.includes(name)).map((r) => r.config);
  const robotBlocks = palette.metamethods.map((m) => callEntry(m.name, m.params, m.returns, true));
  const marked = palette.metamethods.filter((m) => lacking(m.name).length).map((m) => m.name);
  return {
    kind: 'categoryToolbox',
    contents: [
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
      { kind: 'category', name: 'Statements', colour: COLOURS.control, contents: [
        block('cl_if'), block('cl_if', { extraState: { elseif: 0, else: true } }),
        block('cl_if', { extraState: { elseif: 1, else: true } }),
        block('cl_while'),
        block('cl_for', { inputs: {
          INIT: { block: { type: 'cl_var', fields: { TYPE: 'int', NAME: 'i' }, inputs: { INIT: { shadow: { type: 'cl_int', fields: { NUM: 0 } } } } } },
          COND: { block: { type: 'cl_compare', fields: { OP: '<' }, inputs: {
            A: { block: { type: 'cl_var_ref', fields: { NAME: 'i' }, extraState: { type: 'int' } } },
            B: { shadow: { type: 'cl_int', fields: { NUM: 4 } } } } } },
          STEP: { block: { type: 'cl_incr', fields: { NAME: 'i', OP: '++' } } } } }),
        block('cl_var', { fields: { TYPE: 'int', NAME: 'x' }, inputs: { INIT: { shadow: { type: 'cl_int', fields: { NUM: 0 } } } } }),
        block('cl_assign'), block('cl_incr'), block('cl_return'), block('cl_block'), block('cl_comment'),
      ] },
      { kind: 'category', name: 'Goals', colour: COLOURS.goal, contents: goalBlocks(palette.facts || []) },
      { kind: 'category', name: 'Values', colour: COLOURS.value, contents: [
        block('cl_int', { fields: { NUM: 0 } }), block('cl_bool'), block('cl_string'),
        block('cl_var_ref', { extraState: { type: 'int' } }), block('cl_var_ref', { extraState: { type: 'boolean' }, fields: { NAME: 'done' } }),
        block('cl_arith'), block('cl_neg'), block('cl_concat'), block('cl_compare'), block('cl_equal'),
        block('cl_logic'), block('cl_not'),
      ] },
      { kind: 'category', name: 'Robot', colour: COLOURS.robot, contents: [
        ...(marked.length ? [{ kind: 'label', text: `lighter: a robot of the script lacks it (${marked.length})` }] : []),
        ...robotBlocks,
      ] },
      { kind: 'category', name: 'My methods', colour: COLOURS.user, contents: methods.length
        ? methods.map((m) => callEntry(m.name, m.params, m.returns, false))
        : [{ kind: 'label', text: 'the script\'s user methods appear here' }] },
    ],
  };
}
