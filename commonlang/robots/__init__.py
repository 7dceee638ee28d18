"""Robots: robot kind and configuration files, their lookup (script folder,
--config-path, the installed robot libraries), build parameters, the catalog and
its HTML reference."""
