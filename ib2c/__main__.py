"""`python -m ib2c`."""

import sys

from ib2c.cli.main import main

sys.exit(main())
