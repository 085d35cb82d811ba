"""The loop's assembly: laws and estimators found by name (built-in or plug-in), checked
against the scenario, and wired with the plant and the sensor into one Drake diagram
(docs/architecture.md)."""
