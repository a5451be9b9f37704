within ;
package PDNNCircuit "Analog circuit of the LVI-PDNN (Fig. 1 of the paper): integrators, limiters, multipliers and summers with their non-idealities"
  annotation(Documentation(info = "<html>
<p>Component models of the circuit that <code>pdnn_circuit</code> emulates, with every
non-ideality as a parameter. Their defaults are the ideal components. Parameter
names follow the Modelica Standard Library: <code>k</code> (gain or weight),
<code>T</code> (time constant), <code>y_start</code>, <code>uMax</code>/<code>uMin</code>
(limits of the input range), <code>yMax</code> (symmetric output saturation: the op-amp
rails).</p>
<p>The package has its own plain connectors (<code>RealInput</code>,
<code>RealOutput</code>) and needs no other library. A value of 1e300 stands for
infinity (no rail, no leak, no slew limit): it leaves every result unchanged in floating
point. Generated models of a complete circuit are written next to this package by
<code>pdnn-circuit export-modelica</code>.</p>
</html>"));
end PDNNCircuit;
