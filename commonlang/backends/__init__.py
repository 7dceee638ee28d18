"""Back ends: how an IR program is spelt in a language."""
