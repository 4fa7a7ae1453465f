"""scripts/reproduce: rebuild the committed results, verify their fingerprints, write the docs' numbers.

The command line of dem.reproduction (`scripts/reproduce --help` lists every option); docs/reproduce.md says how
it is used.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dem.reproduction import main  # noqa: E402

if __name__ == '__main__':
    sys.exit(main())
