import sys

from foon.cli import main

sys.exit(main())
