within PDNNCircuit;
model AnalogMultiplier "Four-quadrant analog multiplier: y = sat((1 + gainError) clip(x, uMax) w / scale + offset), optional output pole"
  parameter Real scale(unit = "V") = 10 "Output scaling: W = X Y / scale";
  parameter Real gainError = 0 "Relative gain error epsilon_m";
  parameter Real offset(unit = "V") = 0 "Output offset o_m";
  parameter Real yMax(unit = "V") = 1e300 "Output saturation (rail), |y| <= yMax";
  parameter Real uMax(unit = "V") = 1e300 "Input range of x and w: they clip at +-uMax; 1e300: none";
  parameter Real T(unit = "s") = 0 "Output pole 1/(2 pi bandwidth); 0: none";
  parameter Real slewRate(unit = "V/s") = 1e300 "Output slew-rate limit (with T > 0); 1e300: none";
  parameter Real y_start(unit = "V") = 0 "Start value of y when T > 0";
  RealInput x "Signal input X";
  RealInput w "Weight voltage Y = scale * weight";
  RealOutput y(start = y_start) "Output signal";
  Real y_target(unit = "V") "Product the output settles to";
equation
  y_target = noEvent(min(max((1 + gainError)*noEvent(min(max(x, -uMax), uMax))*noEvent(min(max(w, -uMax), uMax))/scale
    + offset, -yMax), yMax));
  if T > 0 then
    der(y) = noEvent(min(max((y_target - y)/T, -slewRate), slewRate));
  else
    y = y_target;
  end if;
end AnalogMultiplier;
