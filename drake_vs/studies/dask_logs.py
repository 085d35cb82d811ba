"""What the logs of a study's own Dask cluster leave out: the races of closing it after a
Ctrl-C, which would add a traceback to the one line "drake-vs: interrupted"."""

import logging


class _CancelRaceFilter(logging.Filter):
    """Drops the NameError that distributed's ``sync`` logs (through tornado) when Ctrl-C
    comes before its coroutine has made its future: its ``cancel`` reads that future unset.
    The interrupt itself goes on as usual."""

    def filter(self, record: logging.LogRecord) -> bool:
        error = record.exc_info[1] if record.exc_info else None
        return not (isinstance(error, NameError) and "'future'" in str(error))


class _ClosedSchedulerFilter(logging.Filter):
    """Drops a local worker's failed heartbeat: its scheduler lives in the study's process,
    so it is gone only when the study closes the cluster (after Ctrl-C, before the worker
    has been told to close)."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not record.getMessage().startswith(
            "Failed to communicate with scheduler during heartbeat")


def _add_once(logger_name: str, kind: type[logging.Filter]) -> None:
    logger = logging.getLogger(logger_name)
    if not any(isinstance(f, kind) for f in logger.filters):
        logger.addFilter(kind())


def quiet_cancel_race() -> None:
    """In the study's process: leave out the cancel race's NameError."""
    _add_once("tornado.application", _CancelRaceFilter)


def quiet_closed_scheduler() -> None:
    """In a local worker's process: leave out the heartbeat that finds the scheduler gone."""
    _add_once("distributed.worker", _ClosedSchedulerFilter)
