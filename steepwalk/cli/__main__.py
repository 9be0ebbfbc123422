"""``python -m steepwalk.cli``: the ``steepwalk`` command (as before the CLI became a package)."""

import sys

from steepwalk.cli import main

sys.exit(main())
