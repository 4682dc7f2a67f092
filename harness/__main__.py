"""``python -m harness`` is the ``clt`` command."""

import sys

from harness.cli import main

sys.exit(main())
