// The CommonLang blocks. Their types, fields and inputs are the ones
// commonlang/studio/blocks.py writes and text.py reads; the sockets' checks are the
// language's types ("int", "boolean", "string"), so a boolean socket takes only
// a boolean block. Calls are one block type each for statements and values, their
// name and parameters in extraState, so the robot palette can offer every
// metamethod without a block type per metamethod.
// Goals (docs/language.md#goals): a fact is no expression, so its block has the check
// "fact" and fits only achieve's and observe's sockets; a world's entries (its
// objects and initial facts) fit only a world block ("world").
import * as Blockly from 'blockly/core';

export const TYPES = ['int', 'boolean', 'string'];
const typeOptions = TYPES.map((t) => [t, t]);
const returnOptions = [['void', 'void'], ...typeOptions];
export const COLOURS = {
  program: '#5b67a5', member: '#5b80a5', statement: '#a5745b', control: '#a5935b',
  value: '#5ba58c', logic: '#5b9aa5', robot: '#8c5ba5', user: '#a55b80', comment: '#888888',
  lacking: '#b9a7c4', goal: '#5ba55b',
  // the palette's robot groups (their blocks keep the robot colour)
  move: '#8c5ba5', sense: '#6d5ba5', message: '#a55ba0',
};

// set by the page: metamethod name -> documentation; robots the script targets
export const context = { docs: {}, factDocs: {}, lacking: () => [] };

function typed(check) { return TYPES.includes(check) ? check : null; }

Blockly.Extensions.register('cl_typed_init', function () {
  const follow = (type) => { const input = this.getInput('INIT'); if (input) input.setCheck(typed(type)); return type; };
  this.getField('TYPE').setValidator(follow);
  follow(this.getFieldValue('TYPE'));
});

// a fact's tooltip: what the robot kinds' <world> say of it
Blockly.Extensions.register('cl_fact_doc', function () {
  this.setTooltip(() => context.factDocs[this.getFieldValue('NAME')]
    || 'A fact about world objects: its name, then the objects, separated by commas.');
});

Blockly.defineBlocksWithJsonArray([
  { type: 'cl_comment', message0: '%1', args0: [{ type: 'field_input', name: 'TEXT', text: '// a note' }],
    previousStatement: null, nextStatement: null, colour: COLOURS.comment,
    tooltip: 'A comment: it stays in the text where it stands.' },
  { type: 'cl_script', message0: 'script %1', args0: [{ type: 'field_input', name: 'NAME', text: 'MyScript' }],
    message1: 'targets %1', args1: [{ type: 'input_statement', name: 'TARGETS', check: 'target' }],
    message2: '%1', args2: [{ type: 'input_statement', name: 'MEMBERS', check: 'member' }],
    previousStatement: 'top', nextStatement: 'top', colour: COLOURS.program,
    tooltip: 'A script: its target pairs (robot kind, robot configuration), then its globals and user methods.' },
  { type: 'cl_target', message0: '( %1 , %2 )',
    args0: [{ type: 'field_input', name: 'KIND', text: 'ArduinoShieldBot' }, { type: 'field_input', name: 'CONFIG', text: 'ShieldBot1' }],
    previousStatement: 'target', nextStatement: 'target', colour: COLOURS.program,
    tooltip: 'A target pair: the robot kind and one robot configuration of it.' },
  { type: 'cl_metamethods', message0: 'metamethodscollection %1', args0: [{ type: 'input_statement', name: 'DECLS', check: 'decl' }],
    previousStatement: 'top', nextStatement: 'top', colour: COLOURS.program,
    tooltip: 'The metamethods the scripts may call: the contract between scripts and robots.' },
  { type: 'cl_meta_decl', message0: 'meta %1 %2 ( %3 )',
    args0: [{ type: 'field_dropdown', name: 'TYPE', options: returnOptions }, { type: 'field_input', name: 'NAME', text: 'Delay' },
      { type: 'field_input', name: 'PARAMS', text: '' }],
    previousStatement: 'decl', nextStatement: 'decl', colour: COLOURS.robot, tooltip: 'A metamethod declaration.' },
  { type: 'cl_global', message0: '%1 %2 = %3',
    args0: [{ type: 'field_dropdown', name: 'TYPE', options: typeOptions }, { type: 'field_input', name: 'NAME', text: 'count' },
      { type: 'input_value', name: 'INIT' }],
    previousStatement: 'member', nextStatement: 'member', colour: COLOURS.member, extensions: ['cl_typed_init'],
    tooltip: 'A script-level variable: it keeps its value across loop() calls.' },
  { type: 'cl_method', message0: '%1 %2 ( %3 )',
    args0: [{ type: 'field_dropdown', name: 'TYPE', options: returnOptions }, { type: 'field_input', name: 'NAME', text: 'loop' },
      { type: 'field_input', name: 'PARAMS', text: '' }],
    message1: '%1', args1: [{ type: 'input_statement', name: 'BODY', check: 'stmt' }],
    previousStatement: 'member', nextStatement: 'member', colour: COLOURS.member,
    tooltip: 'A user method; loop() runs forever, setup() once.' },
  { type: 'cl_world', message0: 'world', message1: '%1', args1: [{ type: 'input_statement', name: 'ENTRIES', check: 'world' }],
    previousStatement: 'member', nextStatement: 'member', colour: COLOURS.goal,
    tooltip: 'The world the robots plan in: its objects by type, and the facts that hold at the start.' },
  { type: 'cl_objects', message0: '%1 %2',
    args0: [{ type: 'field_input', name: 'TYPE', text: 'room' }, { type: 'field_input', name: 'NAMES', text: 'hall, kitchen' }],
    previousStatement: 'world', nextStatement: 'world', colour: COLOURS.goal,
    tooltip: 'World objects of one type: the type (from the robot kinds), then their names, separated by commas.' },
  { type: 'cl_world_fact', message0: '%1 ( %2 )',
    args0: [{ type: 'field_input', name: 'NAME', text: 'at' }, { type: 'field_input', name: 'ARGS', text: 'hall' }],
    previousStatement: 'world', nextStatement: 'world', colour: COLOURS.goal, extensions: ['cl_fact_doc'] },
  { type: 'cl_fact', message0: '%1 ( %2 )',
    args0: [{ type: 'field_input', name: 'NAME', text: 'at' }, { type: 'field_input', name: 'ARGS', text: 'hall' }],
    output: 'fact', colour: COLOURS.goal, extensions: ['cl_fact_doc'] },
  { type: 'cl_observe', message0: 'observe %1 %2', inputsInline: true,
    args0: [{ type: 'input_value', name: 'FACT', check: 'fact' },
      { type: 'field_dropdown', name: 'HOLDS', options: [['holds', 'true'], ['no longer holds', 'false']] }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.goal,
    tooltip: 'A sensor found that the fact holds (or no longer holds): the robot\'s copy of the world changes.' },
  { type: 'cl_var', message0: '%1 %2 = %3',
    args0: [{ type: 'field_dropdown', name: 'TYPE', options: typeOptions }, { type: 'field_input', name: 'NAME', text: 'x' },
      { type: 'input_value', name: 'INIT' }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.statement, extensions: ['cl_typed_init'],
    tooltip: 'Declare a variable.' },
  { type: 'cl_assign', message0: '%1 %2 %3',
    args0: [{ type: 'field_input', name: 'NAME', text: 'x' },
      { type: 'field_dropdown', name: 'OP', options: ['=', '+=', '-=', '*=', '/='].map((o) => [o, o]) },
      { type: 'input_value', name: 'VALUE' }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.statement, tooltip: 'Assign to a variable.' },
  { type: 'cl_incr', message0: '%1 %2',
    args0: [{ type: 'field_input', name: 'NAME', text: 'x' }, { type: 'field_dropdown', name: 'OP', options: [['++', '++'], ['--', '--']] }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.statement, tooltip: 'Add or take one.' },
  { type: 'cl_return', message0: 'return %1', args0: [{ type: 'input_value', name: 'VALUE' }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.control, tooltip: 'Leave the method (with a value).' },
  { type: 'cl_while', message0: 'while %1', args0: [{ type: 'input_value', name: 'COND', check: 'boolean' }],
    message1: '%1', args1: [{ type: 'input_statement', name: 'DO', check: 'stmt' }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.control, tooltip: 'Repeat while the condition holds.' },
  { type: 'cl_for', message0: 'for %1', args0: [{ type: 'input_statement', name: 'INIT', check: 'stmt' }],
    message1: 'while %1', args1: [{ type: 'input_value', name: 'COND', check: 'boolean' }],
    message2: 'step %1', args2: [{ type: 'input_statement', name: 'STEP', check: 'stmt' }],
    message3: 'do %1', args3: [{ type: 'input_statement', name: 'DO', check: 'stmt' }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.control, tooltip: 'for (init; condition; step) { ... }' },
  { type: 'cl_block', message0: '{ %1 }', args0: [{ type: 'input_statement', name: 'DO', check: 'stmt' }],
    previousStatement: 'stmt', nextStatement: 'stmt', colour: COLOURS.control, tooltip: 'A block: its declarations are its own.' },
  { type: 'cl_int', message0: '%1', args0: [{ type: 'field_number', name: 'NUM', value: 0, precision: 1 }],
    output: 'int', colour: COLOURS.value, tooltip: 'An int (32 bits).' },
  { type: 'cl_bool', message0: '%1', args0: [{ type: 'field_dropdown', name: 'VALUE', options: [['true', 'true'], ['false', 'false']] }],
    output: 'boolean', colour: COLOURS.logic, tooltip: 'true or false' },
  { type: 'cl_string', message0: '" %1 "', args0: [{ type: 'field_input', name: 'TEXT', text: '' }],
    output: 'string', colour: COLOURS.value, tooltip: 'A string.' },
  { type: 'cl_neg', message0: '- %1', args0: [{ type: 'input_value', name: 'VALUE', check: 'int' }],
    output: 'int', colour: COLOURS.value, tooltip: 'Minus.' },
  { type: 'cl_not', message0: 'not %1', args0: [{ type: 'input_value', name: 'VALUE', check: 'boolean' }],
    output: 'boolean', colour: COLOURS.logic, tooltip: '! (not)' },
  { type: 'cl_arith', message0: '%1 %2 %3', inputsInline: true,
    args0: [{ type: 'input_value', name: 'A', check: 'int' }, { type: 'field_dropdown', name: 'OP', options: ['+', '-', '*', '/', '%'].map((o) => [o, o]) },
      { type: 'input_value', name: 'B', check: 'int' }],
    output: 'int', colour: COLOURS.value, tooltip: 'Integer arithmetic: / truncates toward zero, % takes the sign of the dividend.' },
  { type: 'cl_concat', message0: '%1 + %2', inputsInline: true,
    args0: [{ type: 'input_value', name: 'A' }, { type: 'input_value', name: 'B' }],
    output: 'string', colour: COLOURS.value, tooltip: 'Join texts (an int is written out).' },
  { type: 'cl_compare', message0: '%1 %2 %3', inputsInline: true,
    args0: [{ type: 'input_value', name: 'A', check: 'int' }, { type: 'field_dropdown', name: 'OP', options: ['<', '>', '<=', '>='].map((o) => [o, o]) },
      { type: 'input_value', name: 'B', check: 'int' }],
    output: 'boolean', colour: COLOURS.logic, tooltip: 'Compare two ints.' },
  { type: 'cl_equal', message0: '%1 %2 %3', inputsInline: true,
    args0: [{ type: 'input_value', name: 'A' }, { type: 'field_dropdown', name: 'OP', options: [['==', '=='], ['!=', '!=']] },
      { type: 'input_value', name: 'B' }],
    output: 'boolean', colour: COLOURS.logic, tooltip: 'Equal or not (strings compare their contents).' },
  { type: 'cl_logic', message0: '%1 %2 %3', inputsInline: true,
    args0: [{ type: 'input_value', name: 'A', check: 'boolean' },
      { type: 'field_dropdown', name: 'OP', options: ['&&', '||', '!&&', '!||'].map((o) => [o, o]) },
      { type: 'input_value', name: 'B', check: 'boolean' }],
    output: 'boolean', colour: COLOURS.logic, tooltip: '&& and || short-circuit; !&& is NAND, !|| is NOR.' },
]);

// A variable reference: its type (from the checker) decides where it fits.
Blockly.Blocks.cl_var_ref = {
  init() {
    this.appendDummyInput().appendField(new Blockly.FieldTextInput('x'), 'NAME');
    this.state_ = { type: null };
    this.setOutput(true, null);
    this.setColour(COLOURS.value);
    this.setTooltip('A variable.');
  },
  saveExtraState() { return { type: this.state_.type }; },
  loadExtraState(state) {
    this.state_ = { type: typed(state && state.type) };
    this.setOutput(true, this.state_.type);
    this.setColour(this.state_.type === 'boolean' ? COLOURS.logic : COLOURS.value);
  },
};

// Rebuilding a block's inputs would dispose of what is plugged into them: the real
// blocks are unplugged first and plugged back, the shadows restored from their state.
function keepChildren(block, rebuild) {
  const kept = {};
  for (const input of block.inputList) {
    const connection = input.connection;
    if (!connection) continue;
    const target = connection.targetBlock();
    const real = target && !target.isShadow() ? target : null;
    kept[input.name] = { shadow: connection.getShadowState(true), real };
    if (real) real.unplug();
  }
  rebuild();
  for (const [name, { shadow, real }] of Object.entries(kept)) {
    const input = block.getInput(name);
    if (!input || !input.connection) continue;
    if (shadow) input.connection.setShadowState(shadow);
    const link = real && (real.outputConnection || real.previousConnection);
    if (link && block.workspace.connectionChecker.canConnect(input.connection, link, false)) {
      input.connection.connect(link);
    }
  }
}

function callBlock(statement) {
  return {
    init() {
      this.state_ = { name: 'Delay', params: [], returns: statement ? 'void' : 'int', meta: true };
      this.setInputsInline(true);
      if (statement) {
        this.setPreviousStatement(true, 'stmt');
        this.setNextStatement(true, 'stmt');
      }
      this.rebuild_();
    },
    saveExtraState() { return { ...this.state_ }; },
    loadExtraState(state) {
      this.state_ = { name: String(state.name || ''), params: Array.isArray(state.params) ? state.params : [],
        returns: state.returns || null, meta: state.meta !== false };
      this.rebuild_();
    },
    rebuild_() {
      for (const input of [...this.inputList]) this.removeInput(input.name);
      this.appendDummyInput('HEAD').appendField(this.state_.name, 'LABEL');
      this.markLacking_();
      this.state_.params.forEach((param, i) => {
        const [type, name] = Array.isArray(param) ? param : [null, `arg${i + 1}`];
        this.appendValueInput(`ARG${i}`).setCheck(typed(type)).appendField(name || '');
      });
      if (!statement) this.setOutput(true, typed(this.state_.returns));
      const doc = context.docs[this.state_.name];
      this.setTooltip(doc || (this.state_.meta ? `metamethod ${this.state_.name}` : `user method ${this.state_.name}`));
    },
    // the robots of the script that lack this metamethod, said on the block
    markLacking_() {
      const head = this.getInput('HEAD');
      if (this.getField('LACKING')) head.removeField('LACKING');
      const lacking = this.state_.meta ? context.lacking(this.state_.name) : [];
      if (lacking.length) head.appendField(`(not on ${lacking.join(', ')})`, 'LACKING');
      this.setColour(this.state_.meta ? (lacking.length ? COLOURS.lacking : COLOURS.robot) : COLOURS.user);
    },
    refreshLacking_() { this.markLacking_(); },
  };
}
Blockly.Blocks.cl_call_stmt = callBlock(true);
Blockly.Blocks.cl_call = callBlock(false);

// if / else if / else: how many branches is extraState; the context menu adds them.
Blockly.Blocks.cl_if = {
  init() {
    this.state_ = { elseif: 0, else: false };
    this.setPreviousStatement(true, 'stmt');
    this.setNextStatement(true, 'stmt');
    this.setColour(COLOURS.control);
    this.setTooltip('if the condition holds, do the first blocks; else the next branch.');
    this.rebuild_();
  },
  saveExtraState() { return { ...this.state_ }; },
  loadExtraState(state) {
    this.state_ = { elseif: Math.max(0, Number(state.elseif) || 0), else: !!state.else };
    this.rebuild_();
  },
  rebuild_() {
    for (const input of [...this.inputList]) this.removeInput(input.name);
    for (let i = 0; i <= this.state_.elseif; i++) {
      this.appendValueInput(`IF${i}`).setCheck('boolean').appendField(i === 0 ? 'if' : 'else if');
      this.appendStatementInput(`DO${i}`).setCheck('stmt');
    }
    if (this.state_.else) this.appendStatementInput('ELSE').setCheck('stmt').appendField('else');
  },
  customContextMenu(options) {
    const change = (update) => () => {
      Blockly.Events.setGroup(true);
      const before = JSON.stringify(this.saveExtraState());
      keepChildren(this, () => { update(); this.rebuild_(); });
      Blockly.Events.fire(new (Blockly.Events.get(Blockly.Events.BLOCK_CHANGE))(
        this, 'mutation', null, before, JSON.stringify(this.saveExtraState())));
      Blockly.Events.setGroup(false);
    };
    options.push({ text: 'add else if', enabled: true, callback: change(() => { this.state_.elseif += 1; }) });
    options.push(this.state_.else
      ? { text: 'remove else', enabled: true, callback: change(() => { this.state_.else = false; }) }
      : { text: 'add else', enabled: true, callback: change(() => { this.state_.else = true; }) });
  },
};

// achieve fact && fact ...: how many facts is extraState; the context menu adds them.
Blockly.Blocks.cl_achieve = {
  init() {
    this.state_ = { facts: 1 };
    this.setPreviousStatement(true, 'stmt');
    this.setNextStatement(true, 'stmt');
    this.setInputsInline(true);
    this.setColour(COLOURS.goal);
    this.setTooltip('A goal: colc plans the action calls that make every fact true.');
    this.rebuild_();
  },
  saveExtraState() { return { ...this.state_ }; },
  loadExtraState(state) {
    this.state_ = { facts: Math.max(1, Number(state.facts) || 1) };
    this.rebuild_();
  },
  rebuild_() {
    for (const input of [...this.inputList]) this.removeInput(input.name);
    for (let i = 0; i < this.state_.facts; i++) {
      this.appendValueInput(`FACT${i}`).setCheck('fact').appendField(i === 0 ? 'achieve' : 'and');
    }
  },
  customContextMenu(options) {
    const change = (update) => () => {
      Blockly.Events.setGroup(true);
      const before = JSON.stringify(this.saveExtraState());
      keepChildren(this, () => { update(); this.rebuild_(); });
      Blockly.Events.fire(new (Blockly.Events.get(Blockly.Events.BLOCK_CHANGE))(
        this, 'mutation', null, before, JSON.stringify(this.saveExtraState())));
      Blockly.Events.setGroup(false);
    };
    options.push({ text: 'add a fact', enabled: true, callback: change(() => { this.state_.facts += 1; }) });
    options.push({ text: 'remove the last fact', enabled: this.state_.facts > 1,
      callback: change(() => { this.state_.facts = Math.max(1, this.state_.facts - 1); }) });
  },
};
