<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="fuzzcsv" guid="{fuzz-csv-1}"
  numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="fuzzcsv" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="K"><BaseUnit K="1"/><DisplayUnit name="degC" factor="1" offset="-273.15"/>
      <DisplayUnit name="tiny" factor="1e-300"/><DisplayUnit name="huge" factor="1e300" offset="1e300"/></Unit>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="km" factor="0.001"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="delta" valueReference="0" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="temp" valueReference="1" causality="input" variability="continuous"><Real unit="K" start="300"/></ScalarVariable>
    <ScalarVariable name="len" valueReference="2" causality="input" variability="discrete"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="u [m]" valueReference="3" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="4" causality="parameter" variability="tunable"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="count" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="1" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="input" variability="discrete"><String start=""/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="6" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>
