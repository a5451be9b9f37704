within PDNNCircuit;
model Summer "Inverting-amplifier summer: y = sat(k*u + offset), optional first-order pole T der(y) = sat(...) - y"
  parameter Integer nu(min = 1) = 1 "Number of inputs";
  parameter Real k[nu] = ones(nu) "Input gains: nominal sign times (1 + gain error)";
  parameter Real offset(unit = "V") = 0 "Output offset (1 + nu) V_os (op-amp offset times its noise gain)";
  parameter Real yMax(unit = "V") = 1e300 "Output saturation (rail)";
  parameter Real T(unit = "s") = 0 "Output pole (1 + nu)/(2 pi GBW); 0: none";
  parameter Real y_start(unit = "V") = 0 "Start value of y when T > 0";
  RealInput u[nu] "Input signals";
  RealOutput y(start = y_start) "Output signal";
  Real y_target(unit = "V") "Output the summer settles to";
equation
  y_target = noEvent(min(max(k*u + offset, -yMax), yMax));
  if T > 0 then
    T*der(y) = y_target - y;
  else
    y = y_target;
  end if;
end Summer;
