"""Configuration: the typed dataclasses that describe a run (the Scenario and its parts), their
YAML loading and their own checks. Nothing here builds a system (docs/architecture.md)."""
