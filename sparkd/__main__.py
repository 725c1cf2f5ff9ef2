"""`python -m sparkd` is the `sparkd` command."""

import sys

from sparkd.cli import main

sys.exit(main())
