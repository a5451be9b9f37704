"""Independent simulators (ngspice, rumoca) run on the exported circuit and compared in a tube."""
