<?xml version="1.0" encoding="UTF-8"?>
<!-- Test fixture for the harness (hand-written): a linear oscillator
     x'' + 2*zeta*w0*x' + w0^2*x = F/m, stepped exactly (matrix exponential plus the
     particular solution of an input that is linear over the step). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Oscillator"
  guid="{5c8a3f0e-8f0d-4d3e-9a57-harness-oscillator-1}"
  description="Linear oscillator with a closed-form step, for the fmurun tests"
  generationTool="hand-written"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="@MODEL_IDENTIFIER@"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
      <DisplayUnit name="rpm" factor="60"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1" offset="-273.15"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real quantity="Angle" unit="rad" displayUnit="deg"/></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01" tolerance="1e-6"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact"><Real unit="m" start="1"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="v" valueReference="1" causality="output" variability="continuous" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="F" valueReference="2" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="w0" valueReference="3" causality="parameter" variability="fixed"><Real unit="rad/s" start="2"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="m" valueReference="4" causality="parameter" variability="fixed"><Real unit="kg" start="1"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="zeta" valueReference="5" causality="parameter" variability="fixed" description="damping ratio, used when damped is true"><Real start="0.1"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="angle" valueReference="6" causality="parameter" variability="fixed"><Real declaredType="Angle" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="speed" valueReference="7" causality="parameter" variability="fixed"><Real unit="1/s" displayUnit="rpm" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="discard_at" valueReference="8" causality="parameter" variability="fixed" description="DoStep returns fmi2Discard when time passes this (negative: never)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="angle_out" valueReference="9" causality="output" variability="discrete"><Real declaredType="Angle"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="speed_out" valueReference="10" causality="output" variability="discrete"><Real unit="1/s" displayUnit="rpm"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="F_out" valueReference="11" causality="output" variability="continuous"><Real unit="N"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="time_out" valueReference="12" causality="output" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="resource_value" valueReference="13" causality="output" variability="discrete" description="the number in resources/value.txt"><Real/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="temp" valueReference="14" causality="parameter" variability="fixed"><Real unit="K" displayUnit="degC" start="300"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="temp_out" valueReference="15" causality="output" variability="discrete"><Real unit="K" displayUnit="degC"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="count" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="count_out" valueReference="1" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="steps" valueReference="2" causality="output" variability="discrete" description="fmi2DoStep calls so far"><Integer/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="damped" valueReference="0" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="damped_out" valueReference="1" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed"><String start="osc"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="label_out" valueReference="1" causality="output" variability="discrete"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies="3"/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="18" dependencies="17"/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="23" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="16"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="21"/>
      <Unknown index="23"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
