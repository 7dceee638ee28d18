"""MQTT as colc's robots use it: topic rules, the framed serial line protocol and the
serial bridge for robots without a network."""
