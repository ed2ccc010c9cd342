"""``python -m drake_dmp.cli``: the ``drake-dmp`` command."""

import sys

from . import main

sys.exit(main())
