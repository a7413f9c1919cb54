"""``python -m symsusp``: the command line (same as the ``symsusp`` script)."""

import sys

try:
    from symsusp.cli import main
except KeyboardInterrupt:          # Ctrl-C while the interpreter imports the CLI
    sys.stderr.write("symsusp: interrupted\n")
    sys.exit(130)

sys.exit(main())
