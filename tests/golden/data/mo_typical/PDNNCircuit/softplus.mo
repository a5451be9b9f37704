within PDNNCircuit;
function softplus "ln(1 + exp(x)) without overflow (numpy's logaddexp(0, x))"
  input Real x;
  output Real y;
algorithm
  y := noEvent(max(x, 0) + log(1 + exp(-abs(x))));
end softplus;
