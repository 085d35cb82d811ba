"""The log records of closing a study's Dask cluster after Ctrl-C that a study drops
(drake_vs.studies.dask_logs): distributed's ``sync`` cancelling a future it has not made yet
(tornado logs the NameError), and a local worker's heartbeat finding the scheduler gone."""

import logging

from drake_vs.studies import dask_logs


def logged(caplog, logger_name: str, message: str, error: Exception | None = None) -> bool:
    caplog.clear()
    logger = logging.getLogger(logger_name)
    try:
        if error is not None:
            raise error
        logger.error(message)
    except Exception:
        logger.exception(message)
    return bool(caplog.records)


def test_only_the_cancel_race_is_dropped(caplog):
    caplog.set_level(logging.ERROR)
    logger = logging.getLogger("tornado.application")
    before = list(logger.filters)  # a study earlier in this process may have connected
    logger.filters.clear()
    try:
        race = NameError("cannot access free variable 'future' where it is not associated "
                         "with a value in enclosing scope")
        callback = "Exception in callback cancel"
        assert logged(caplog, logger.name, callback, race)  # untouched until a study connects
        dask_logs.quiet_cancel_race()
        dask_logs.quiet_cancel_race()  # once only
        assert len(logger.filters) == 1
        assert not logged(caplog, logger.name, callback, race)
        assert logged(caplog, logger.name, callback, NameError("name 'x' is not defined"))
        assert logged(caplog, logger.name, callback, ValueError("'future'"))
    finally:
        logger.filters[:] = before


def test_only_the_heartbeat_to_a_closed_scheduler_is_dropped(caplog):
    caplog.set_level(logging.ERROR)
    logger = logging.getLogger("distributed.worker")
    before = list(logger.filters)
    logger.filters.clear()
    try:
        heartbeat = "Failed to communicate with scheduler during heartbeat."
        assert logged(caplog, logger.name, heartbeat)
        dask_logs.quiet_closed_scheduler()
        dask_logs.quiet_closed_scheduler()  # once only
        assert len(logger.filters) == 1
        assert not logged(caplog, logger.name, heartbeat, OSError("Stream is closed"))
        assert logged(caplog, logger.name, "Compute Failed")  # a worker's other errors stay
    finally:
        logger.filters[:] = before
