"""Editor support for CommonLang: a TextMate grammar, a VS Code extension folder and a
language server, all derived from the compiler's own grammar and checks."""
