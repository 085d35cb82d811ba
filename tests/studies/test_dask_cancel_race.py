"""The one log record of distributed's Ctrl-C race that a study drops
(drake_vs.studies.dask_cluster): its ``sync`` cancels a future it has not made yet, and
tornado logs the NameError."""

import logging

from drake_vs.studies import dask_cluster


def logged(caplog, error: Exception) -> bool:
    caplog.clear()
    try:
        raise error
    except Exception:
        logging.getLogger("tornado.application").exception("Exception in callback cancel")
    return bool(caplog.records)


def test_only_the_cancel_race_is_dropped(caplog):
    caplog.set_level(logging.ERROR)
    logger = logging.getLogger("tornado.application")
    before = list(logger.filters)  # a study earlier in this process may have connected
    logger.filters.clear()
    try:
        race = NameError("cannot access free variable 'future' where it is not associated "
                         "with a value in enclosing scope")
        assert logged(caplog, race)  # until a study connects, tornado's log is untouched
        dask_cluster._quiet_cancel_race()
        dask_cluster._quiet_cancel_race()  # once only
        assert len(logger.filters) == 1
        assert not logged(caplog, race)
        assert logged(caplog, NameError("name 'x' is not defined"))
        assert logged(caplog, ValueError("'future'"))
    finally:
        logger.filters[:] = before
