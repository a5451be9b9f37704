<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  guid="{GUID}"
  modelName="PDNNCircuit"
  description="LVI-PDNN analog QP-solver circuit (Li et al. 2016, Fig. 1): k = 30, n = 4, circuit ideal, seed 0, dense"
  generationTool="pdnn-circuit 0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="PDNNCircuit"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="false"
    providesDirectionalDerivative="false">
    <SourceFiles>
        <File name="model.c"/>
        <File name="board.c"/>
        <File name="stiff.c"/>
        <File name="fmi2.c"/>
    </SourceFiles>
  </CoSimulation>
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
    <ScalarVariable name="M[1,1]" valueReference="0" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.48005000781250007"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,2]" valueReference="1" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.00017501562500000007"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,3]" valueReference="2" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.16001250000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,4]" valueReference="3" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-7.500000000000003e-05"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,5]" valueReference="4" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,6]" valueReference="5" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,7]" valueReference="6" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,8]" valueReference="7" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,9]" valueReference="8" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,10]" valueReference="9" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,11]" valueReference="10" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,12]" valueReference="11" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,13]" valueReference="12" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,14]" valueReference="13" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,15]" valueReference="14" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,16]" valueReference="15" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,17]" valueReference="16" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,18]" valueReference="17" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,19]" valueReference="18" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2999375"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,20]" valueReference="19" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0075000000000000015"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,21]" valueReference="20" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,22]" valueReference="21" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,23]" valueReference="22" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,24]" valueReference="23" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,25]" valueReference="24" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,26]" valueReference="25" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,27]" valueReference="26" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,28]" valueReference="27" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2999375"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,29]" valueReference="28" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0075000000000000015"/>
    </ScalarVariable>
    <ScalarVariable name="M[1,30]" valueReference="29" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,1]" valueReference="30" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.00017501562500000007"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,2]" valueReference="31" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.48050003125000007"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,3]" valueReference="32" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-2.5000000000000015e-05"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,4]" valueReference="33" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.16015000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,5]" valueReference="34" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,6]" valueReference="35" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,7]" valueReference="36" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,8]" valueReference="37" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,9]" valueReference="38" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,10]" valueReference="39" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,11]" valueReference="40" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,12]" valueReference="41" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,13]" valueReference="42" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,14]" valueReference="43" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,15]" valueReference="44" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,16]" valueReference="45" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,17]" valueReference="46" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,18]" valueReference="47" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,19]" valueReference="48" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.00012500000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,20]" valueReference="49" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.015000000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,21]" valueReference="50" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.30000000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,22]" valueReference="51" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,23]" valueReference="52" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,24]" valueReference="53" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,25]" valueReference="54" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,26]" valueReference="55" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,27]" valueReference="56" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,28]" valueReference="57" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.00012500000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,29]" valueReference="58" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.015000000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[2,30]" valueReference="59" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.30000000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,1]" valueReference="60" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.16001250000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,2]" valueReference="61" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-2.5000000000000015e-05"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,3]" valueReference="62" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.3000125"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,4]" valueReference="63" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-2.500000000000001e-05"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,5]" valueReference="64" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,6]" valueReference="65" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,7]" valueReference="66" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,8]" valueReference="67" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,9]" valueReference="68" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,10]" valueReference="69" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,11]" valueReference="70" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,12]" valueReference="71" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,13]" valueReference="72" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,14]" valueReference="73" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,15]" valueReference="74" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,16]" valueReference="75" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,17]" valueReference="76" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,18]" valueReference="77" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,19]" valueReference="78" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,20]" valueReference="79" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,21]" valueReference="80" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,22]" valueReference="81" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,23]" valueReference="82" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,24]" valueReference="83" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,25]" valueReference="84" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,26]" valueReference="85" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,27]" valueReference="86" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,28]" valueReference="87" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,29]" valueReference="88" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[3,30]" valueReference="89" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,1]" valueReference="90" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-7.500000000000003e-05"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,2]" valueReference="91" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.16015000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,3]" valueReference="92" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-2.500000000000001e-05"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,4]" valueReference="93" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.30005000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,5]" valueReference="94" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,6]" valueReference="95" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,7]" valueReference="96" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,8]" valueReference="97" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,9]" valueReference="98" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,10]" valueReference="99" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,11]" valueReference="100" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,12]" valueReference="101" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,13]" valueReference="102" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,14]" valueReference="103" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,15]" valueReference="104" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,16]" valueReference="105" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,17]" valueReference="106" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,18]" valueReference="107" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,19]" valueReference="108" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,20]" valueReference="109" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,21]" valueReference="110" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,22]" valueReference="111" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,23]" valueReference="112" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,24]" valueReference="113" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,25]" valueReference="114" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,26]" valueReference="115" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,27]" valueReference="116" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,28]" valueReference="117" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,29]" valueReference="118" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[4,30]" valueReference="119" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,1]" valueReference="120" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,2]" valueReference="121" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,3]" valueReference="122" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,4]" valueReference="123" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,5]" valueReference="124" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,6]" valueReference="125" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,7]" valueReference="126" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,8]" valueReference="127" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,9]" valueReference="128" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,10]" valueReference="129" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,11]" valueReference="130" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,12]" valueReference="131" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,13]" valueReference="132" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,14]" valueReference="133" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,15]" valueReference="134" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,16]" valueReference="135" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,17]" valueReference="136" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,18]" valueReference="137" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,19]" valueReference="138" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,20]" valueReference="139" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,21]" valueReference="140" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,22]" valueReference="141" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,23]" valueReference="142" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,24]" valueReference="143" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,25]" valueReference="144" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,26]" valueReference="145" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,27]" valueReference="146" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,28]" valueReference="147" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,29]" valueReference="148" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[5,30]" valueReference="149" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,1]" valueReference="150" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,2]" valueReference="151" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,3]" valueReference="152" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,4]" valueReference="153" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,5]" valueReference="154" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,6]" valueReference="155" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,7]" valueReference="156" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,8]" valueReference="157" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,9]" valueReference="158" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,10]" valueReference="159" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,11]" valueReference="160" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,12]" valueReference="161" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,13]" valueReference="162" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,14]" valueReference="163" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,15]" valueReference="164" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,16]" valueReference="165" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,17]" valueReference="166" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,18]" valueReference="167" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,19]" valueReference="168" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,20]" valueReference="169" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,21]" valueReference="170" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,22]" valueReference="171" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,23]" valueReference="172" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,24]" valueReference="173" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,25]" valueReference="174" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,26]" valueReference="175" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,27]" valueReference="176" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,28]" valueReference="177" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,29]" valueReference="178" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[6,30]" valueReference="179" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,1]" valueReference="180" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,2]" valueReference="181" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,3]" valueReference="182" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,4]" valueReference="183" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,5]" valueReference="184" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,6]" valueReference="185" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,7]" valueReference="186" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,8]" valueReference="187" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,9]" valueReference="188" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,10]" valueReference="189" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,11]" valueReference="190" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,12]" valueReference="191" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,13]" valueReference="192" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,14]" valueReference="193" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,15]" valueReference="194" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,16]" valueReference="195" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,17]" valueReference="196" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,18]" valueReference="197" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,19]" valueReference="198" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,20]" valueReference="199" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,21]" valueReference="200" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,22]" valueReference="201" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,23]" valueReference="202" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,24]" valueReference="203" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,25]" valueReference="204" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,26]" valueReference="205" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,27]" valueReference="206" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,28]" valueReference="207" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,29]" valueReference="208" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[7,30]" valueReference="209" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,1]" valueReference="210" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,2]" valueReference="211" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,3]" valueReference="212" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,4]" valueReference="213" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,5]" valueReference="214" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,6]" valueReference="215" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,7]" valueReference="216" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,8]" valueReference="217" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,9]" valueReference="218" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,10]" valueReference="219" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,11]" valueReference="220" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,12]" valueReference="221" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,13]" valueReference="222" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,14]" valueReference="223" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,15]" valueReference="224" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,16]" valueReference="225" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,17]" valueReference="226" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,18]" valueReference="227" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,19]" valueReference="228" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,20]" valueReference="229" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,21]" valueReference="230" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,22]" valueReference="231" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,23]" valueReference="232" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,24]" valueReference="233" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,25]" valueReference="234" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,26]" valueReference="235" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,27]" valueReference="236" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,28]" valueReference="237" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,29]" valueReference="238" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[8,30]" valueReference="239" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,1]" valueReference="240" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,2]" valueReference="241" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,3]" valueReference="242" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,4]" valueReference="243" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,5]" valueReference="244" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,6]" valueReference="245" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,7]" valueReference="246" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,8]" valueReference="247" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,9]" valueReference="248" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,10]" valueReference="249" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,11]" valueReference="250" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,12]" valueReference="251" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,13]" valueReference="252" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,14]" valueReference="253" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,15]" valueReference="254" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,16]" valueReference="255" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,17]" valueReference="256" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,18]" valueReference="257" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,19]" valueReference="258" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,20]" valueReference="259" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,21]" valueReference="260" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,22]" valueReference="261" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,23]" valueReference="262" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,24]" valueReference="263" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,25]" valueReference="264" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,26]" valueReference="265" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,27]" valueReference="266" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,28]" valueReference="267" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,29]" valueReference="268" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[9,30]" valueReference="269" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,1]" valueReference="270" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,2]" valueReference="271" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,3]" valueReference="272" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,4]" valueReference="273" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,5]" valueReference="274" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,6]" valueReference="275" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,7]" valueReference="276" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,8]" valueReference="277" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,9]" valueReference="278" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,10]" valueReference="279" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,11]" valueReference="280" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,12]" valueReference="281" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,13]" valueReference="282" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,14]" valueReference="283" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,15]" valueReference="284" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,16]" valueReference="285" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,17]" valueReference="286" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,18]" valueReference="287" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,19]" valueReference="288" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,20]" valueReference="289" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,21]" valueReference="290" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,22]" valueReference="291" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,23]" valueReference="292" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,24]" valueReference="293" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,25]" valueReference="294" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,26]" valueReference="295" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,27]" valueReference="296" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,28]" valueReference="297" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,29]" valueReference="298" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[10,30]" valueReference="299" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,1]" valueReference="300" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,2]" valueReference="301" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,3]" valueReference="302" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,4]" valueReference="303" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,5]" valueReference="304" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,6]" valueReference="305" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,7]" valueReference="306" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,8]" valueReference="307" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,9]" valueReference="308" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,10]" valueReference="309" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,11]" valueReference="310" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,12]" valueReference="311" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,13]" valueReference="312" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,14]" valueReference="313" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,15]" valueReference="314" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,16]" valueReference="315" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,17]" valueReference="316" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,18]" valueReference="317" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,19]" valueReference="318" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,20]" valueReference="319" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,21]" valueReference="320" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,22]" valueReference="321" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,23]" valueReference="322" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,24]" valueReference="323" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,25]" valueReference="324" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,26]" valueReference="325" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,27]" valueReference="326" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,28]" valueReference="327" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,29]" valueReference="328" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[11,30]" valueReference="329" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,1]" valueReference="330" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,2]" valueReference="331" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,3]" valueReference="332" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,4]" valueReference="333" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-1.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,5]" valueReference="334" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,6]" valueReference="335" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,7]" valueReference="336" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,8]" valueReference="337" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,9]" valueReference="338" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,10]" valueReference="339" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,11]" valueReference="340" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,12]" valueReference="341" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,13]" valueReference="342" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,14]" valueReference="343" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,15]" valueReference="344" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,16]" valueReference="345" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,17]" valueReference="346" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,18]" valueReference="347" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,19]" valueReference="348" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,20]" valueReference="349" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,21]" valueReference="350" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,22]" valueReference="351" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,23]" valueReference="352" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,24]" valueReference="353" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,25]" valueReference="354" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,26]" valueReference="355" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,27]" valueReference="356" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,28]" valueReference="357" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,29]" valueReference="358" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[12,30]" valueReference="359" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,1]" valueReference="360" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,2]" valueReference="361" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,3]" valueReference="362" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,4]" valueReference="363" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,5]" valueReference="364" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,6]" valueReference="365" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,7]" valueReference="366" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,8]" valueReference="367" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,9]" valueReference="368" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,10]" valueReference="369" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,11]" valueReference="370" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,12]" valueReference="371" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,13]" valueReference="372" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,14]" valueReference="373" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,15]" valueReference="374" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,16]" valueReference="375" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,17]" valueReference="376" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,18]" valueReference="377" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,19]" valueReference="378" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,20]" valueReference="379" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,21]" valueReference="380" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,22]" valueReference="381" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,23]" valueReference="382" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,24]" valueReference="383" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,25]" valueReference="384" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,26]" valueReference="385" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,27]" valueReference="386" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,28]" valueReference="387" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,29]" valueReference="388" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[13,30]" valueReference="389" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,1]" valueReference="390" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,2]" valueReference="391" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,3]" valueReference="392" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,4]" valueReference="393" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,5]" valueReference="394" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,6]" valueReference="395" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,7]" valueReference="396" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,8]" valueReference="397" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,9]" valueReference="398" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,10]" valueReference="399" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,11]" valueReference="400" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,12]" valueReference="401" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,13]" valueReference="402" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,14]" valueReference="403" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,15]" valueReference="404" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,16]" valueReference="405" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,17]" valueReference="406" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,18]" valueReference="407" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,19]" valueReference="408" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,20]" valueReference="409" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,21]" valueReference="410" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,22]" valueReference="411" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,23]" valueReference="412" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,24]" valueReference="413" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,25]" valueReference="414" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,26]" valueReference="415" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,27]" valueReference="416" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,28]" valueReference="417" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,29]" valueReference="418" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[14,30]" valueReference="419" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,1]" valueReference="420" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,2]" valueReference="421" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,3]" valueReference="422" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,4]" valueReference="423" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,5]" valueReference="424" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,6]" valueReference="425" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,7]" valueReference="426" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,8]" valueReference="427" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,9]" valueReference="428" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,10]" valueReference="429" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,11]" valueReference="430" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,12]" valueReference="431" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,13]" valueReference="432" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,14]" valueReference="433" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,15]" valueReference="434" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,16]" valueReference="435" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,17]" valueReference="436" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,18]" valueReference="437" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,19]" valueReference="438" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,20]" valueReference="439" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,21]" valueReference="440" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,22]" valueReference="441" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,23]" valueReference="442" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,24]" valueReference="443" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,25]" valueReference="444" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,26]" valueReference="445" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,27]" valueReference="446" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,28]" valueReference="447" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,29]" valueReference="448" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[15,30]" valueReference="449" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,1]" valueReference="450" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,2]" valueReference="451" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,3]" valueReference="452" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,4]" valueReference="453" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,5]" valueReference="454" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,6]" valueReference="455" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,7]" valueReference="456" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,8]" valueReference="457" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,9]" valueReference="458" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,10]" valueReference="459" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,11]" valueReference="460" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,12]" valueReference="461" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,13]" valueReference="462" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,14]" valueReference="463" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,15]" valueReference="464" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,16]" valueReference="465" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,17]" valueReference="466" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,18]" valueReference="467" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,19]" valueReference="468" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,20]" valueReference="469" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,21]" valueReference="470" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,22]" valueReference="471" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,23]" valueReference="472" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,24]" valueReference="473" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,25]" valueReference="474" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,26]" valueReference="475" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,27]" valueReference="476" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,28]" valueReference="477" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,29]" valueReference="478" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[16,30]" valueReference="479" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,1]" valueReference="480" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,2]" valueReference="481" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,3]" valueReference="482" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,4]" valueReference="483" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,5]" valueReference="484" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,6]" valueReference="485" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,7]" valueReference="486" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,8]" valueReference="487" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,9]" valueReference="488" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,10]" valueReference="489" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,11]" valueReference="490" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,12]" valueReference="491" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,13]" valueReference="492" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,14]" valueReference="493" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,15]" valueReference="494" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,16]" valueReference="495" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,17]" valueReference="496" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,18]" valueReference="497" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,19]" valueReference="498" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,20]" valueReference="499" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,21]" valueReference="500" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,22]" valueReference="501" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,23]" valueReference="502" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,24]" valueReference="503" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,25]" valueReference="504" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,26]" valueReference="505" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,27]" valueReference="506" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,28]" valueReference="507" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,29]" valueReference="508" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[17,30]" valueReference="509" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,1]" valueReference="510" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,2]" valueReference="511" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,3]" valueReference="512" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,4]" valueReference="513" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,5]" valueReference="514" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,6]" valueReference="515" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,7]" valueReference="516" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,8]" valueReference="517" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,9]" valueReference="518" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,10]" valueReference="519" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,11]" valueReference="520" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,12]" valueReference="521" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,13]" valueReference="522" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,14]" valueReference="523" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,15]" valueReference="524" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,16]" valueReference="525" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,17]" valueReference="526" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,18]" valueReference="527" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,19]" valueReference="528" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,20]" valueReference="529" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,21]" valueReference="530" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,22]" valueReference="531" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,23]" valueReference="532" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,24]" valueReference="533" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,25]" valueReference="534" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,26]" valueReference="535" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,27]" valueReference="536" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,28]" valueReference="537" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,29]" valueReference="538" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[18,30]" valueReference="539" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,1]" valueReference="540" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2999375"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,2]" valueReference="541" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.00012500000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,3]" valueReference="542" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,4]" valueReference="543" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,5]" valueReference="544" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,6]" valueReference="545" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,7]" valueReference="546" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,8]" valueReference="547" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,9]" valueReference="548" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,10]" valueReference="549" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,11]" valueReference="550" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,12]" valueReference="551" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,13]" valueReference="552" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,14]" valueReference="553" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,15]" valueReference="554" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,16]" valueReference="555" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,17]" valueReference="556" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,18]" valueReference="557" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,19]" valueReference="558" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,20]" valueReference="559" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,21]" valueReference="560" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,22]" valueReference="561" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,23]" valueReference="562" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,24]" valueReference="563" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,25]" valueReference="564" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,26]" valueReference="565" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,27]" valueReference="566" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,28]" valueReference="567" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,29]" valueReference="568" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[19,30]" valueReference="569" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,1]" valueReference="570" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0075000000000000015"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,2]" valueReference="571" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.015000000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,3]" valueReference="572" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,4]" valueReference="573" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,5]" valueReference="574" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,6]" valueReference="575" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,7]" valueReference="576" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,8]" valueReference="577" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,9]" valueReference="578" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,10]" valueReference="579" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,11]" valueReference="580" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,12]" valueReference="581" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,13]" valueReference="582" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,14]" valueReference="583" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,15]" valueReference="584" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,16]" valueReference="585" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,17]" valueReference="586" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,18]" valueReference="587" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,19]" valueReference="588" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,20]" valueReference="589" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,21]" valueReference="590" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,22]" valueReference="591" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,23]" valueReference="592" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,24]" valueReference="593" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,25]" valueReference="594" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,26]" valueReference="595" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,27]" valueReference="596" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,28]" valueReference="597" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,29]" valueReference="598" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[20,30]" valueReference="599" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,1]" valueReference="600" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,2]" valueReference="601" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.30000000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,3]" valueReference="602" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,4]" valueReference="603" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,5]" valueReference="604" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,6]" valueReference="605" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,7]" valueReference="606" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,8]" valueReference="607" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,9]" valueReference="608" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,10]" valueReference="609" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,11]" valueReference="610" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,12]" valueReference="611" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,13]" valueReference="612" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,14]" valueReference="613" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,15]" valueReference="614" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,16]" valueReference="615" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,17]" valueReference="616" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,18]" valueReference="617" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,19]" valueReference="618" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,20]" valueReference="619" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,21]" valueReference="620" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,22]" valueReference="621" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,23]" valueReference="622" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,24]" valueReference="623" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,25]" valueReference="624" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,26]" valueReference="625" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,27]" valueReference="626" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,28]" valueReference="627" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,29]" valueReference="628" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[21,30]" valueReference="629" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,1]" valueReference="630" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,2]" valueReference="631" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,3]" valueReference="632" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,4]" valueReference="633" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,5]" valueReference="634" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,6]" valueReference="635" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,7]" valueReference="636" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,8]" valueReference="637" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,9]" valueReference="638" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,10]" valueReference="639" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,11]" valueReference="640" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,12]" valueReference="641" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,13]" valueReference="642" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,14]" valueReference="643" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,15]" valueReference="644" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,16]" valueReference="645" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,17]" valueReference="646" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,18]" valueReference="647" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,19]" valueReference="648" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,20]" valueReference="649" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,21]" valueReference="650" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,22]" valueReference="651" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,23]" valueReference="652" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,24]" valueReference="653" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,25]" valueReference="654" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,26]" valueReference="655" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,27]" valueReference="656" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,28]" valueReference="657" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,29]" valueReference="658" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[22,30]" valueReference="659" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,1]" valueReference="660" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,2]" valueReference="661" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,3]" valueReference="662" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,4]" valueReference="663" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,5]" valueReference="664" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,6]" valueReference="665" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,7]" valueReference="666" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,8]" valueReference="667" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,9]" valueReference="668" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,10]" valueReference="669" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,11]" valueReference="670" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,12]" valueReference="671" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,13]" valueReference="672" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,14]" valueReference="673" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,15]" valueReference="674" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,16]" valueReference="675" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,17]" valueReference="676" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,18]" valueReference="677" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,19]" valueReference="678" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,20]" valueReference="679" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,21]" valueReference="680" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,22]" valueReference="681" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,23]" valueReference="682" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,24]" valueReference="683" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,25]" valueReference="684" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,26]" valueReference="685" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,27]" valueReference="686" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,28]" valueReference="687" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,29]" valueReference="688" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[23,30]" valueReference="689" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,1]" valueReference="690" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,2]" valueReference="691" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,3]" valueReference="692" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,4]" valueReference="693" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,5]" valueReference="694" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,6]" valueReference="695" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,7]" valueReference="696" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,8]" valueReference="697" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,9]" valueReference="698" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,10]" valueReference="699" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,11]" valueReference="700" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,12]" valueReference="701" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,13]" valueReference="702" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,14]" valueReference="703" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,15]" valueReference="704" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,16]" valueReference="705" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,17]" valueReference="706" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,18]" valueReference="707" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,19]" valueReference="708" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,20]" valueReference="709" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,21]" valueReference="710" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,22]" valueReference="711" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,23]" valueReference="712" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,24]" valueReference="713" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,25]" valueReference="714" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,26]" valueReference="715" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,27]" valueReference="716" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,28]" valueReference="717" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,29]" valueReference="718" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[24,30]" valueReference="719" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,1]" valueReference="720" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,2]" valueReference="721" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,3]" valueReference="722" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,4]" valueReference="723" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,5]" valueReference="724" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,6]" valueReference="725" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,7]" valueReference="726" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,8]" valueReference="727" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,9]" valueReference="728" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,10]" valueReference="729" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,11]" valueReference="730" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,12]" valueReference="731" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,13]" valueReference="732" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,14]" valueReference="733" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,15]" valueReference="734" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,16]" valueReference="735" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,17]" valueReference="736" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,18]" valueReference="737" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,19]" valueReference="738" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,20]" valueReference="739" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,21]" valueReference="740" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,22]" valueReference="741" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,23]" valueReference="742" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,24]" valueReference="743" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,25]" valueReference="744" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,26]" valueReference="745" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,27]" valueReference="746" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,28]" valueReference="747" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,29]" valueReference="748" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[25,30]" valueReference="749" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,1]" valueReference="750" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,2]" valueReference="751" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,3]" valueReference="752" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,4]" valueReference="753" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,5]" valueReference="754" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,6]" valueReference="755" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,7]" valueReference="756" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,8]" valueReference="757" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,9]" valueReference="758" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,10]" valueReference="759" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,11]" valueReference="760" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,12]" valueReference="761" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,13]" valueReference="762" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,14]" valueReference="763" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,15]" valueReference="764" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,16]" valueReference="765" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,17]" valueReference="766" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,18]" valueReference="767" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,19]" valueReference="768" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,20]" valueReference="769" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,21]" valueReference="770" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,22]" valueReference="771" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,23]" valueReference="772" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,24]" valueReference="773" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,25]" valueReference="774" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,26]" valueReference="775" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,27]" valueReference="776" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,28]" valueReference="777" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,29]" valueReference="778" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[26,30]" valueReference="779" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,1]" valueReference="780" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,2]" valueReference="781" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,3]" valueReference="782" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,4]" valueReference="783" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,5]" valueReference="784" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,6]" valueReference="785" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,7]" valueReference="786" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,8]" valueReference="787" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,9]" valueReference="788" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,10]" valueReference="789" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,11]" valueReference="790" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,12]" valueReference="791" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,13]" valueReference="792" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,14]" valueReference="793" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,15]" valueReference="794" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,16]" valueReference="795" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,17]" valueReference="796" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,18]" valueReference="797" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,19]" valueReference="798" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,20]" valueReference="799" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,21]" valueReference="800" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,22]" valueReference="801" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,23]" valueReference="802" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,24]" valueReference="803" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,25]" valueReference="804" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,26]" valueReference="805" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,27]" valueReference="806" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,28]" valueReference="807" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,29]" valueReference="808" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[27,30]" valueReference="809" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,1]" valueReference="810" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2999375"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,2]" valueReference="811" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.00012500000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,3]" valueReference="812" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,4]" valueReference="813" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,5]" valueReference="814" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,6]" valueReference="815" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,7]" valueReference="816" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,8]" valueReference="817" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,9]" valueReference="818" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,10]" valueReference="819" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,11]" valueReference="820" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,12]" valueReference="821" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,13]" valueReference="822" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,14]" valueReference="823" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,15]" valueReference="824" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,16]" valueReference="825" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,17]" valueReference="826" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,18]" valueReference="827" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,19]" valueReference="828" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,20]" valueReference="829" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,21]" valueReference="830" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,22]" valueReference="831" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,23]" valueReference="832" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,24]" valueReference="833" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,25]" valueReference="834" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,26]" valueReference="835" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,27]" valueReference="836" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,28]" valueReference="837" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,29]" valueReference="838" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[28,30]" valueReference="839" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,1]" valueReference="840" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0075000000000000015"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,2]" valueReference="841" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.015000000000000003"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,3]" valueReference="842" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0025000000000000005"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,4]" valueReference="843" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.005000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,5]" valueReference="844" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,6]" valueReference="845" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,7]" valueReference="846" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,8]" valueReference="847" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,9]" valueReference="848" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,10]" valueReference="849" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,11]" valueReference="850" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,12]" valueReference="851" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,13]" valueReference="852" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,14]" valueReference="853" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,15]" valueReference="854" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,16]" valueReference="855" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,17]" valueReference="856" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,18]" valueReference="857" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,19]" valueReference="858" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,20]" valueReference="859" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,21]" valueReference="860" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,22]" valueReference="861" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,23]" valueReference="862" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,24]" valueReference="863" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,25]" valueReference="864" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,26]" valueReference="865" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,27]" valueReference="866" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,28]" valueReference="867" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,29]" valueReference="868" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[29,30]" valueReference="869" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,1]" valueReference="870" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,2]" valueReference="871" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.30000000000000004"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,3]" valueReference="872" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,4]" valueReference="873" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,5]" valueReference="874" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,6]" valueReference="875" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,7]" valueReference="876" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,8]" valueReference="877" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,9]" valueReference="878" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,10]" valueReference="879" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,11]" valueReference="880" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,12]" valueReference="881" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,13]" valueReference="882" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,14]" valueReference="883" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,15]" valueReference="884" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,16]" valueReference="885" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,17]" valueReference="886" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,18]" valueReference="887" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,19]" valueReference="888" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,20]" valueReference="889" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,21]" valueReference="890" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,22]" valueReference="891" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,23]" valueReference="892" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,24]" valueReference="893" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,25]" valueReference="894" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,26]" valueReference="895" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,27]" valueReference="896" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,28]" valueReference="897" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,29]" valueReference="898" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="M[30,30]" valueReference="899" causality="input" variability="continuous" description="LVI matrix entry (multiplier weight)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="900" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.022258711835498733"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="901" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.0873532749709841"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="902" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.011705715923236704"/>
    </ScalarVariable>
    <ScalarVariable name="p[4]" valueReference="903" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.04308359448371408"/>
    </ScalarVariable>
    <ScalarVariable name="p[5]" valueReference="904" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[6]" valueReference="905" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[7]" valueReference="906" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[8]" valueReference="907" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[9]" valueReference="908" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[10]" valueReference="909" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[11]" valueReference="910" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[12]" valueReference="911" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="p[13]" valueReference="912" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.017695276982785"/>
    </ScalarVariable>
    <ScalarVariable name="p[14]" valueReference="913" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.054418983712084"/>
    </ScalarVariable>
    <ScalarVariable name="p[15]" valueReference="914" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="p[16]" valueReference="915" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.019055751575587"/>
    </ScalarVariable>
    <ScalarVariable name="p[17]" valueReference="916" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0575164181272592"/>
    </ScalarVariable>
    <ScalarVariable name="p[18]" valueReference="917" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="p[19]" valueReference="918" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0204936620287683"/>
    </ScalarVariable>
    <ScalarVariable name="p[20]" valueReference="919" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0605798406776143"/>
    </ScalarVariable>
    <ScalarVariable name="p[21]" valueReference="920" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="1.0707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="p[22]" valueReference="921" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9823047230172152"/>
    </ScalarVariable>
    <ScalarVariable name="p[23]" valueReference="922" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9455810162879159"/>
    </ScalarVariable>
    <ScalarVariable name="p[24]" valueReference="923" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9292036732051034"/>
    </ScalarVariable>
    <ScalarVariable name="p[25]" valueReference="924" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9809442484244131"/>
    </ScalarVariable>
    <ScalarVariable name="p[26]" valueReference="925" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9424835818727407"/>
    </ScalarVariable>
    <ScalarVariable name="p[27]" valueReference="926" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9292036732051034"/>
    </ScalarVariable>
    <ScalarVariable name="p[28]" valueReference="927" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9795063379712315"/>
    </ScalarVariable>
    <ScalarVariable name="p[29]" valueReference="928" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9394201593223857"/>
    </ScalarVariable>
    <ScalarVariable name="p[30]" valueReference="929" causality="input" variability="continuous" description="LVI vector entry (source)">
      <Real start="0.9292036732051034"/>
    </ScalarVariable>
    <ScalarVariable name="lo[1]" valueReference="930" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="lo[2]" valueReference="931" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="lo[3]" valueReference="932" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="lo[4]" valueReference="933" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="lo[5]" valueReference="934" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[6]" valueReference="935" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[7]" valueReference="936" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[8]" valueReference="937" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[9]" valueReference="938" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[10]" valueReference="939" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[11]" valueReference="940" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[12]" valueReference="941" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[13]" valueReference="942" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[14]" valueReference="943" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[15]" valueReference="944" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[16]" valueReference="945" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[17]" valueReference="946" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[18]" valueReference="947" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[19]" valueReference="948" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[20]" valueReference="949" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[21]" valueReference="950" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[22]" valueReference="951" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[23]" valueReference="952" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[24]" valueReference="953" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[25]" valueReference="954" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[26]" valueReference="955" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[27]" valueReference="956" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[28]" valueReference="957" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[29]" valueReference="958" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lo[30]" valueReference="959" causality="input" variability="continuous" description="lower limiter threshold (&lt;= -1e30: -inf)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="hi[1]" valueReference="960" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="hi[2]" valueReference="961" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="hi[3]" valueReference="962" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="hi[4]" valueReference="963" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="hi[5]" valueReference="964" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[6]" valueReference="965" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[7]" valueReference="966" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[8]" valueReference="967" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[9]" valueReference="968" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[10]" valueReference="969" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[11]" valueReference="970" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[12]" valueReference="971" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[13]" valueReference="972" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[14]" valueReference="973" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[15]" valueReference="974" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[16]" valueReference="975" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[17]" valueReference="976" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[18]" valueReference="977" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[19]" valueReference="978" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[20]" valueReference="979" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[21]" valueReference="980" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[22]" valueReference="981" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[23]" valueReference="982" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[24]" valueReference="983" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[25]" valueReference="984" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[26]" valueReference="985" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[27]" valueReference="986" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[28]" valueReference="987" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[29]" valueReference="988" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="hi[30]" valueReference="989" causality="input" variability="continuous" description="upper limiter threshold (&gt;= 1e30: +inf)">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="d[1]" valueReference="990" causality="output" variability="continuous" description="integrator output (primal), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[2]" valueReference="991" causality="output" variability="continuous" description="integrator output (primal), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[3]" valueReference="992" causality="output" variability="continuous" description="integrator output (primal), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[4]" valueReference="993" causality="output" variability="continuous" description="integrator output (primal), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[5]" valueReference="994" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[6]" valueReference="995" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[7]" valueReference="996" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[8]" valueReference="997" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[9]" valueReference="998" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[10]" valueReference="999" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[11]" valueReference="1000" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[12]" valueReference="1001" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[13]" valueReference="1002" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[14]" valueReference="1003" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[15]" valueReference="1004" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[16]" valueReference="1005" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[17]" valueReference="1006" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[18]" valueReference="1007" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[19]" valueReference="1008" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[20]" valueReference="1009" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[21]" valueReference="1010" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[22]" valueReference="1011" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[23]" valueReference="1012" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[24]" valueReference="1013" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[25]" valueReference="1014" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[26]" valueReference="1015" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[27]" valueReference="1016" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[28]" valueReference="1017" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[29]" valueReference="1018" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="d[30]" valueReference="1019" causality="output" variability="continuous" description="integrator output (dual), problem units">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="residual" valueReference="1020" causality="output" variability="continuous" description="projection residual ||P(d - (M d + p)) - d||_inf of the programmed LVI">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="settle_time" valueReference="1021" causality="output" variability="continuous" description="circuit time since the inputs last changed, frozen once settled">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="convergence_rate" valueReference="1051" causality="output" variability="continuous" description="fitted exponential decay rate of the quiescence ||lambda dd/dt||_2 since the inputs last changed (least squares of its log over the points between 10 % of its peak and tol); NaN with fewer than 4 such points">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="lambda" valueReference="1022" causality="parameter" variability="fixed" initial="exact" description="integrator time constant lambda = RC (gamma = 1/lambda)">
      <Real unit="s" start="1e-06"/>
    </ScalarVariable>
    <ScalarVariable name="lam_tol" valueReference="1023" causality="parameter" variability="fixed" initial="exact" description="relative tolerance of each integrator's lambda, [0, 1)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="int_dc_gain" valueReference="1024" causality="parameter" variability="fixed" initial="exact" description="integrator op-amp DC gain A0 (leak -d/A0); &gt;= 1e30: ideal">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="int_offset" valueReference="1025" causality="parameter" variability="fixed" initial="exact" description="integrator input offset bound">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="slew_rate" valueReference="1026" causality="parameter" variability="fixed" initial="exact" description="integrator slew-rate limit; &gt;= 1e30: ideal">
      <Real unit="V/s" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="int_gbw" valueReference="1027" causality="parameter" variability="fixed" initial="exact" description="integrator op-amp gain-bandwidth product (a pole in series with each integrator); &gt;= 1e30: ideal">
      <Real unit="Hz" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="sum_gain_tol" valueReference="1028" causality="parameter" variability="fixed" initial="exact" description="relative error bound of each summer input weight">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sum_offset" valueReference="1029" causality="parameter" variability="fixed" initial="exact" description="summer input offset bound (times the noise gain)">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gbw" valueReference="1030" causality="parameter" variability="fixed" initial="exact" description="summer op-amp gain-bandwidth product (output pole); &gt;= 1e30: ideal">
      <Real unit="Hz" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="mul_gain_tol" valueReference="1031" causality="parameter" variability="fixed" initial="exact" description="relative gain error bound of each multiplier">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mul_offset" valueReference="1032" causality="parameter" variability="fixed" initial="exact" description="multiplier output offset bound">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mul_range" valueReference="1033" causality="parameter" variability="fixed" initial="exact" description="largest |M[i,j]| a multiplier realises (an input beyond it is an error); &gt;= 1e30: unbounded">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="mul_bits" valueReference="1034" causality="parameter" variability="fixed" initial="exact" description="resolution of the weights, bits with the sign: M realised as q*rint(M/q), q = mul_range/2^(bits-1); &gt;= 1e30: exact">
      <Real start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="mul_input_range" valueReference="1035" causality="parameter" variability="fixed" initial="exact" description="multiplier signal input range (the input clips beyond it); &gt;= 1e30: unbounded">
      <Real unit="V" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="mul_bandwidth" valueReference="1036" causality="parameter" variability="fixed" initial="exact" description="multiplier bandwidth (a first-order pole at each multiplier output); &gt;= 1e30: ideal">
      <Real unit="Hz" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="mul_slew_rate" valueReference="1037" causality="parameter" variability="fixed" initial="exact" description="multiplier output slew-rate limit (needs a finite mul_bandwidth); &gt;= 1e30: ideal">
      <Real unit="V/s" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="lim_threshold_tol" valueReference="1038" causality="parameter" variability="fixed" initial="exact" description="limiter threshold error bound">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lim_knee" valueReference="1039" causality="parameter" variability="fixed" initial="exact" description="limiter soft-knee width; 0: hard clip">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lim_recovery" valueReference="1040" causality="parameter" variability="fixed" initial="exact" description="limiter overdrive recovery time constant; 0: instant recovery">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rail" valueReference="1041" causality="parameter" variability="fixed" initial="exact" description="op-amp output saturation +-rail; &gt;= 1e30: none">
      <Real unit="V" start="1e+30"/>
    </ScalarVariable>
    <ScalarVariable name="kappa" valueReference="1042" causality="parameter" variability="fixed" initial="exact" description="signal scale, volts per problem unit">
      <Real unit="V/unit" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="tol" valueReference="1043" causality="parameter" variability="fixed" initial="exact" description="settling tolerance: quiescent when ||lambda dd/dt||_2 &lt;= tol*kappa (problem units)">
      <Real start="1e-06"/>
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="1044" causality="parameter" variability="fixed" initial="exact" description="ODE integrator, an index without unit: 0 auto (stiff where the stiffness bound makes explicit steps stability-bound), 1 explicit (DOPRI5; IMEX ARK5(4)8L with lags), 2 stiff (RODAS4, dense LU)">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="settled" valueReference="1045" causality="output" variability="discrete" description="integrators quiescent since the inputs last changed">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="max_steps" valueReference="1046" causality="parameter" variability="fixed" initial="exact" description="ODE step budget of one doStep">
      <Integer start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="1047" causality="local" variability="constant" initial="exact" description="seed of the sampled component values (fixed at export)">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1048" causality="local" variability="constant" initial="exact" description="neurons">
      <Integer start="30"/>
    </ScalarVariable>
    <ScalarVariable name="n" valueReference="1049" causality="local" variability="constant" initial="exact" description="primal variables">
      <Integer start="4"/>
    </ScalarVariable>
    <ScalarVariable name="steps" valueReference="1050" causality="local" variability="discrete" initial="calculated" description="ODE steps taken since instantiation">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="991"/>
      <Unknown index="992"/>
      <Unknown index="993"/>
      <Unknown index="994"/>
      <Unknown index="995"/>
      <Unknown index="996"/>
      <Unknown index="997"/>
      <Unknown index="998"/>
      <Unknown index="999"/>
      <Unknown index="1000"/>
      <Unknown index="1001"/>
      <Unknown index="1002"/>
      <Unknown index="1003"/>
      <Unknown index="1004"/>
      <Unknown index="1005"/>
      <Unknown index="1006"/>
      <Unknown index="1007"/>
      <Unknown index="1008"/>
      <Unknown index="1009"/>
      <Unknown index="1010"/>
      <Unknown index="1011"/>
      <Unknown index="1012"/>
      <Unknown index="1013"/>
      <Unknown index="1014"/>
      <Unknown index="1015"/>
      <Unknown index="1016"/>
      <Unknown index="1017"/>
      <Unknown index="1018"/>
      <Unknown index="1019"/>
      <Unknown index="1020"/>
      <Unknown index="1021"/>
      <Unknown index="1022"/>
      <Unknown index="1023"/>
      <Unknown index="1047"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="991"/>
      <Unknown index="992"/>
      <Unknown index="993"/>
      <Unknown index="994"/>
      <Unknown index="995"/>
      <Unknown index="996"/>
      <Unknown index="997"/>
      <Unknown index="998"/>
      <Unknown index="999"/>
      <Unknown index="1000"/>
      <Unknown index="1001"/>
      <Unknown index="1002"/>
      <Unknown index="1003"/>
      <Unknown index="1004"/>
      <Unknown index="1005"/>
      <Unknown index="1006"/>
      <Unknown index="1007"/>
      <Unknown index="1008"/>
      <Unknown index="1009"/>
      <Unknown index="1010"/>
      <Unknown index="1011"/>
      <Unknown index="1012"/>
      <Unknown index="1013"/>
      <Unknown index="1014"/>
      <Unknown index="1015"/>
      <Unknown index="1016"/>
      <Unknown index="1017"/>
      <Unknown index="1018"/>
      <Unknown index="1019"/>
      <Unknown index="1020"/>
      <Unknown index="1021"/>
      <Unknown index="1022"/>
      <Unknown index="1023"/>
      <Unknown index="1047"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
