import sys

from UrbanWB.cli import supervised_main

if __name__ == "__main__":  # worker processes (spawn) import this module too
    sys.exit(supervised_main())
