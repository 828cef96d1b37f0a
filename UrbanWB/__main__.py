import sys

from UrbanWB.cli import main

sys.exit(main())
