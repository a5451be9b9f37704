within PDNNCircuit;
model Multiplier "Programmable multiplier (multiplying DAC): y = sat((1 + gainError) k clip(u, uMax) + offset), optional output pole"
  parameter Real k = 1 "Programmed weight M[i,j] (dimensionless; quantised to the DAC's code)";
  parameter Real gainError = 0 "Relative gain error epsilon_m";
  parameter Real offset(unit = "V") = 0 "Output offset o_m";
  parameter Real yMax(unit = "V") = 1e300 "Output saturation (rail), |y| <= yMax";
  parameter Real uMax(unit = "V") = 1e300 "Input range: the input clips at +-uMax; 1e300: none";
  parameter Real T(unit = "s") = 0 "Output pole 1/(2 pi bandwidth); 0: none";
  parameter Real slewRate(unit = "V/s") = 1e300 "Output slew-rate limit (with T > 0); 1e300: none";
  parameter Real y_start(unit = "V") = 0 "Start value of y when T > 0";
  RealInput u "Input signal";
  RealOutput y(start = y_start) "Output signal";
  Real y_target(unit = "V") "Product the output settles to";
equation
  y_target = noEvent(min(max((1 + gainError)*k*noEvent(min(max(u, -uMax), uMax)) + offset, -yMax), yMax));
  if T > 0 then
    der(y) = noEvent(min(max((y_target - y)/T, -slewRate), slewRate));
  else
    y = y_target;
  end if;
end Multiplier;
