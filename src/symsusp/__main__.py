"""``python -m symsusp``: the command line (same as the ``symsusp`` script)."""

import sys

from symsusp.cli import main

sys.exit(main())
