"""`python -m commonlang` is the same as the `colc` command."""

import sys

from commonlang.cli.main import main

sys.exit(main())
