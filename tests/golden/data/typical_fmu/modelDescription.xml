<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  instantiationToken="{GUID}"
  modelName="PDNNCircuit"
  description="LVI-PDNN analog QP-solver circuit (Li et al. 2016, Fig. 1): k = 30, n = 4, circuit typical, seed 2, dense"
  generationTool="pdnn-circuit 0.1.0"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="PDNNCircuit"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    hasEventMode="false"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V/s"><BaseUnit kg="1" m="2" s="-4" A="-1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="V/unit"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors (always logged)"/>
    <Category name="logAll" description="everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="9.999999999999999e-05" stepSize="1e-06"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s" description="simulation time"/>
    <Float64 name="M" valueReference="1" causality="input" variability="continuous" description="LVI matrix (multiplier weights), k x k, row-major" start="0.48005000781250007 -0.00017501562500000007 0.16001250000000003 -7.500000000000003e-05 -1.0 -0.0 -1.0 -0.0 1.0 0.0 1.0 0.0 -0.1 -0.0 -0.0 -0.2 0.0025000000000000005 -0.0 -0.2999375 0.0075000000000000015 -0.0 0.1 0.0 0.0 0.2 -0.0025000000000000005 0.0 0.2999375 -0.0075000000000000015 0.0 -0.00017501562500000007 0.48050003125000007 -2.5000000000000015e-05 0.16015000000000004 -0.0 -1.0 -0.0 -1.0 0.0 1.0 0.0 1.0 -0.0 -0.0 -0.1 -0.0 -0.005000000000000001 -0.2 -0.00012500000000000003 -0.015000000000000003 -0.30000000000000004 0.0 0.0 0.1 0.0 0.005000000000000001 0.2 0.00012500000000000003 0.015000000000000003 0.30000000000000004 0.16001250000000003 -2.5000000000000015e-05 0.3000125 -2.500000000000001e-05 -0.0 -0.0 -1.0 -0.0 0.0 0.0 1.0 0.0 -0.0 -0.0 -0.0 -0.1 -0.0 -0.0 -0.2 0.0025000000000000005 -0.0 0.0 0.0 0.0 0.1 0.0 0.0 0.2 -0.0025000000000000005 0.0 -7.500000000000003e-05 0.16015000000000004 -2.500000000000001e-05 0.30005000000000004 -0.0 -0.0 -0.0 -1.0 0.0 0.0 0.0 1.0 -0.0 -0.0 -0.0 -0.0 -0.0 -0.1 -0.0 -0.005000000000000001 -0.2 0.0 0.0 0.0 0.0 0.0 0.1 0.0 0.005000000000000001 0.2 1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 1.0 0.0 1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 1.0 0.0 1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -1.0 -0.0 -0.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0 -1.0 -0.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -1.0 -0.0 -1.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0 -1.0 -0.0 -1.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.1 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.1 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.2 0.0 0.1 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0025000000000000005 0.005000000000000001 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.2 0.0 0.1 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.2999375 0.00012500000000000003 0.2 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0075000000000000015 0.015000000000000003 -0.0025000000000000005 0.005000000000000001 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.30000000000000004 0.0 0.2 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.1 -0.0 -0.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0 -0.0 -0.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0 -0.1 -0.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.2 -0.0 -0.1 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0025000000000000005 -0.005000000000000001 -0.0 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0 -0.2 -0.0 -0.1 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.2999375 -0.00012500000000000003 -0.2 -0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0075000000000000015 -0.015000000000000003 0.0025000000000000005 -0.005000000000000001 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 -0.0 -0.30000000000000004 -0.0 -0.2 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="30"/>
      <Dimension start="30"/>
    </Float64>
    <Float64 name="p" valueReference="2" causality="input" variability="continuous" description="LVI vector (sources)" start="0.022258711835498733 0.0873532749709841 0.011705715923236704 0.04308359448371408 1.0 1.0 1.0 1.0 1.0 1.0 1.0 1.0 1.017695276982785 1.054418983712084 1.0707963267948966 1.019055751575587 1.0575164181272592 1.0707963267948966 1.0204936620287683 1.0605798406776143 1.0707963267948966 0.9823047230172152 0.9455810162879159 0.9292036732051034 0.9809442484244131 0.9424835818727407 0.9292036732051034 0.9795063379712315 0.9394201593223857 0.9292036732051034">
      <Dimension start="30"/>
    </Float64>
    <Float64 name="lo" valueReference="3" causality="input" variability="continuous" description="lower limiter thresholds (&lt;= -1e30: -inf)" start="-0.1 -0.1 -0.1 -0.1 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0">
      <Dimension start="30"/>
    </Float64>
    <Float64 name="hi" valueReference="4" causality="input" variability="continuous" description="upper limiter thresholds (&gt;= 1e30: +inf)" start="0.1 0.1 0.1 0.1 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30 1e+30">
      <Dimension start="30"/>
    </Float64>
    <Float64 name="d" valueReference="5" causality="output" variability="continuous" description="integrator outputs, problem units: d[1..4] primal, d[5..30] dual">
      <Dimension start="30"/>
    </Float64>
    <Float64 name="residual" valueReference="6" causality="output" variability="continuous" description="projection residual ||P(d - (M d + p)) - d||_inf of the programmed LVI"/>
    <Float64 name="settle_time" valueReference="7" causality="output" variability="continuous" unit="s" description="circuit time since the inputs last changed, frozen once settled"/>
    <Float64 name="convergence_rate" valueReference="37" causality="output" variability="continuous" unit="1/s" description="fitted exponential decay rate of the quiescence ||lambda dd/dt||_2 since the inputs last changed (least squares of its log over the points between 10 % of its peak and tol); NaN with fewer than 4 such points"/>
    <Float64 name="lambda" valueReference="8" causality="parameter" variability="fixed" initial="exact" unit="s" description="integrator time constant lambda = RC (gamma = 1/lambda)" start="1e-06"/>
    <Float64 name="lam_tol" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="relative tolerance of each integrator's lambda, [0, 1)" start="0.01"/>
    <Float64 name="int_dc_gain" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="integrator op-amp DC gain A0 (leak -d/A0); &gt;= 1e30: ideal" start="100000.0"/>
    <Float64 name="int_offset" valueReference="11" causality="parameter" variability="fixed" initial="exact" unit="V" description="integrator input offset bound" start="0.0001"/>
    <Float64 name="slew_rate" valueReference="12" causality="parameter" variability="fixed" initial="exact" unit="V/s" description="integrator slew-rate limit; &gt;= 1e30: ideal" start="55000000.0"/>
    <Float64 name="int_gbw" valueReference="13" causality="parameter" variability="fixed" initial="exact" unit="Hz" description="integrator op-amp gain-bandwidth product (a pole in series with each integrator); &gt;= 1e30: ideal" start="65000000.0"/>
    <Float64 name="sum_gain_tol" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="relative error bound of each summer input weight" start="0.001"/>
    <Float64 name="sum_offset" valueReference="15" causality="parameter" variability="fixed" initial="exact" unit="V" description="summer input offset bound (times the noise gain)" start="0.0001"/>
    <Float64 name="gbw" valueReference="16" causality="parameter" variability="fixed" initial="exact" unit="Hz" description="summer op-amp gain-bandwidth product (output pole); &gt;= 1e30: ideal" start="65000000.0"/>
    <Float64 name="mul_gain_tol" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="relative gain error bound of each multiplier" start="0.0005"/>
    <Float64 name="mul_offset" valueReference="18" causality="parameter" variability="fixed" initial="exact" unit="V" description="multiplier output offset bound" start="0.0005"/>
    <Float64 name="mul_range" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="largest |M[i,j]| a multiplier realises (an input beyond it is an error); &gt;= 1e30: unbounded" start="1.0"/>
    <Float64 name="mul_bits" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="resolution of the weights, bits with the sign: M realised as q*rint(M/q), q = mul_range/2^(bits-1); &gt;= 1e30: exact" start="14.0"/>
    <Float64 name="mul_input_range" valueReference="21" causality="parameter" variability="fixed" initial="exact" unit="V" description="multiplier signal input range (the input clips beyond it); &gt;= 1e30: unbounded" start="1e+30"/>
    <Float64 name="mul_bandwidth" valueReference="22" causality="parameter" variability="fixed" initial="exact" unit="Hz" description="multiplier bandwidth (a first-order pole at each multiplier output); &gt;= 1e30: ideal" start="10000000.0"/>
    <Float64 name="mul_slew_rate" valueReference="23" causality="parameter" variability="fixed" initial="exact" unit="V/s" description="multiplier output slew-rate limit (needs a finite mul_bandwidth); &gt;= 1e30: ideal" start="1e+30"/>
    <Float64 name="lim_threshold_tol" valueReference="24" causality="parameter" variability="fixed" initial="exact" unit="V" description="limiter threshold error bound" start="0.001"/>
    <Float64 name="lim_knee" valueReference="25" causality="parameter" variability="fixed" initial="exact" unit="V" description="limiter soft-knee width; 0: hard clip" start="0.005"/>
    <Float64 name="lim_recovery" valueReference="26" causality="parameter" variability="fixed" initial="exact" unit="s" description="limiter overdrive recovery time constant; 0: instant recovery" start="0.0"/>
    <Float64 name="rail" valueReference="27" causality="parameter" variability="fixed" initial="exact" unit="V" description="op-amp output saturation +-rail; &gt;= 1e30: none" start="10.0"/>
    <Float64 name="kappa" valueReference="28" causality="parameter" variability="fixed" initial="exact" unit="V/unit" description="signal scale, volts per problem unit" start="4.200891723905677"/>
    <Float64 name="tol" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="settling tolerance: quiescent when ||lambda dd/dt||_2 &lt;= tol*kappa (problem units)" start="1e-06"/>
    <Float64 name="integrator" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="ODE integrator, an index without unit: 0 auto (stiff where the stiffness bound makes explicit steps stability-bound), 1 explicit (DOPRI5; IMEX ARK5(4)8L with lags), 2 stiff (RODAS4, dense LU)" start="0.0"/>
    <Boolean name="settled" valueReference="31" causality="output" variability="discrete" description="integrators quiescent since the inputs last changed"/>
    <Int32 name="max_steps" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="ODE step budget of one doStep" start="1000000"/>
    <Int32 name="seed" valueReference="33" causality="local" variability="constant" initial="exact" description="seed of the sampled component values (fixed at export)" start="2"/>
    <Int32 name="k" valueReference="34" causality="local" variability="constant" initial="exact" description="neurons" start="30"/>
    <Int32 name="n" valueReference="35" causality="local" variability="constant" initial="exact" description="primal variables" start="4"/>
    <Int64 name="steps" valueReference="36" causality="local" variability="discrete" initial="calculated" description="ODE steps taken since instantiation"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5"/>
    <Output valueReference="6"/>
    <Output valueReference="7"/>
    <Output valueReference="37"/>
    <Output valueReference="31"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="31"/>
  </ModelStructure>
</fmiModelDescription>
