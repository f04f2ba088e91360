import sys

from granphon.cli import main

sys.exit(main())
