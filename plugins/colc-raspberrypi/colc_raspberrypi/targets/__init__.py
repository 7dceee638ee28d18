"""The plug-in's target: python_pi/ (target.toml and its template)."""
