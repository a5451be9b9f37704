"""``python -m pdnn_circuit`` runs the command-line interface."""

import sys

from pdnn_circuit.cli.main import main

sys.exit(main())
