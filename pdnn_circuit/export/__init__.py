"""Writers of the circuit: FMU (FMI 2/3), Modelica model, SPICE deck."""
