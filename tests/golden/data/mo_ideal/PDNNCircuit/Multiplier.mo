within PDNNCircuit;
model Multiplier "Programmable multiplier (multiplying DAC): y = sat((1 + gainError) k u + offset)"
  parameter Real k = 1 "Programmed weight M[i,j] (dimensionless)";
  parameter Real gainError = 0 "Relative gain error epsilon_m";
  parameter Real offset(unit = "V") = 0 "Output offset o_m";
  parameter Real yMax(unit = "V") = 1e300 "Output saturation (rail), |y| <= yMax";
  RealInput u "Input signal";
  RealOutput y "Output signal";
equation
  y = noEvent(min(max((1 + gainError)*k*u + offset, -yMax), yMax));
end Multiplier;
