#!/usr/bin/env python
"""Run the benchmark suite: ``python benchmarks/run.py [--quick] [--plot F] [--json-out F]``.

The same as ``pdnn-circuit bench``; every ratio is against baselines measured in the
same run (see pdnn_circuit/bench.py).
"""

import sys

from pdnn_circuit.cli.main import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
