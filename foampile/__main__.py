import sys

from .cli import main

if __name__ == "__main__":  # a guard, so that multiprocessing can import this module safely
    sys.exit(main())
