"""The closed loop: MPC, plant, references, scenarios, co-simulation and its backends."""
