within PDNNCircuit;
model Integrator "Op-amp integrator: T der(y) = k u + offset - y/A0, slew-limited, held at the rails"
  parameter Real k = 1 "Input gain";
  parameter Real T(unit = "s") = 1e-6 "Time constant lambda = RC of this instance";
  parameter Real offset(unit = "V") = 0 "Input offset voltage";
  parameter Real A0 = 1e300 "DC open-loop gain of the op-amp (leak -y/A0); 1e300: ideal";
  parameter Real slewRate(unit = "V/s") = 1e300 "Output slew-rate limit; 1e300: none";
  parameter Real yMax(unit = "V") = 1e300 "Output saturation (rail): the output holds at +-yMax";
  parameter Real y_start(unit = "V") = 0 "Initial output (charge at release)";
  RealInput u "Input signal";
  RealOutput y(start = y_start, fixed = true) "Output signal";
  Real rate(unit = "V/s") "Slew-limited rate of the output";
equation
  rate = noEvent(min(max((k*u + offset - y/A0)/T, -slewRate), slewRate));
  der(y) = if (y >= yMax and rate > 0) or (y <= -yMax and rate < 0) then 0 else rate;
end Integrator;
