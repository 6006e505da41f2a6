"""``python -m singletrack.cli``: the same as the ``singletrack`` command."""

import sys

from singletrack.cli import main

sys.exit(main())
