"""``python -m steepwalk.cli``: the ``steepwalk`` command."""

import sys

from steepwalk.cli import main

sys.exit(main())
