"""The circuit: netlist (Fig. 1), specifications, sampled boards, signal scaling and the numpy circuit model."""
