<?xml version="1.0" encoding="UTF-8"?>
<!-- Test fixture for the system runner (hand-written): x' = g*u, stepped exactly for an
     input held over the step (x += h*g*u), plus sampled Integer/Boolean pass-throughs, so a
     system of these has a closed-form discrete solution for each master algorithm. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="@MODEL_IDENTIFIER@"
  guid="{6d2b1c7e-3a41-4f0e-8c55-harness-integrator-@MODEL_IDENTIFIER@}"
  description="Integrator with a held input, for the fmurun --system tests"
  generationTool="hand-written"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="@MODEL_IDENTIFIER@"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="@X_UNIT@">
      <BaseUnit m="1" factor="@X_FACTOR@"/>
      <DisplayUnit name="@X_DISPLAY@" factor="1000"/>
    </Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact"><Real unit="@X_UNIT@" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real unit="@X_UNIT@" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="g" valueReference="2" causality="parameter" variability="fixed" description="gain of x' = g*u"><Real unit="1/s" start="1"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="fail_at" valueReference="3" causality="parameter" variability="fixed" description="DoStep returns fmi2Discard when a step passes this time (negative: never)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="time_out" valueReference="4" causality="output" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="steps" valueReference="0" causality="output" variability="discrete" description="fmi2DoStep calls so far"><Integer/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="ticks_in" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="ticks_seen" valueReference="2" causality="output" variability="discrete" description="ticks_in at the start of the last step"><Integer/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="odd" valueReference="0" causality="output" variability="discrete" description="steps is odd"><Boolean/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="flag_in" valueReference="1" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="flag_seen" valueReference="2" causality="output" variability="discrete" description="flag_in at the start of the last step"><Boolean/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="label" valueReference="0" causality="output" variability="discrete"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
