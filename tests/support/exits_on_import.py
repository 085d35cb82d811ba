"""A module that ends the program as it is imported (a careless plug-in)."""

import sys

sys.exit(4)
