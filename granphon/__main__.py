"""``python -m granphon``: the command line, :func:`granphon.cli.main`."""

import sys

from granphon.cli import main

sys.exit(main())
