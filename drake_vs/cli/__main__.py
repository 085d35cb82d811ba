"""``python -m drake_vs.cli``: the ``drake-vs`` command."""

import sys

from drake_vs.cli import main

sys.exit(main())
