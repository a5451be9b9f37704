within PDNNCircuit;
model Limiter "Projection onto [uMin, uMax]: hard clip, or a soft knee of width 'knee'"
  parameter Real uMax(unit = "V") = 1e300 "Upper threshold (hi + threshold error); 1e300: none";
  parameter Real uMin(unit = "V") = -1e300 "Lower threshold (lo + threshold error); -1e300: none";
  parameter Real knee(unit = "V") = 0 "Soft-knee width; 0: hard clip";
  RealInput u "Input signal";
  RealOutput y "Output signal";
equation
  if knee > 0 then
    y = (if uMin > -1e299 then uMin + knee*softplus((u - uMin)/knee) else u)
      - (if uMax < 1e299 then knee*softplus((u - uMax)/knee) else 0);
  else
    y = noEvent(min(max(u, uMin), uMax));
  end if;
end Limiter;
