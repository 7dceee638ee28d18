"""CommonLang Studio (`colc studio`): a block editor in the browser over colc's own
parser, checker, formatter, compiler and simulator.

blocks.py turns a program's text into Blockly blocks and text.py turns blocks back
into text; the page (studio/web, bundled into static/) only edits and shows, every
judgement about the program is made here in Python by the same code as the commands.
"""
