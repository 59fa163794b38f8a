"""``python -m sass_bt.cli``."""

import sys

from .app import main

sys.exit(main())
