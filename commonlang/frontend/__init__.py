"""The front end: source text, the textX grammar's parser, the syntax tree, the checks and
constant evaluation. Knows no robot and no target."""
