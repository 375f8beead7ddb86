"""``python -m fourbar.cli``."""

import sys

from . import main

sys.exit(main())
