"""``python -m smoothflight`` is the ``smoothflight`` command."""

import sys

from smoothflight.cli.main import main

sys.exit(main())
