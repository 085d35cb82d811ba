"""One run: simulating a built loop, its termination reasons, its metrics and its result
(docs/architecture.md)."""
