import sys

from ffsm.diagrams.cli import main

sys.exit(main())
