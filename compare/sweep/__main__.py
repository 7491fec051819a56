"""python -m compare.sweep"""

import sys

from compare.sweep.command import main

if __name__ == "__main__":
    sys.exit(main())
