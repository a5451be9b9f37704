"""Studies over circuits: transients, Monte Carlo, component counts, the peer set."""
