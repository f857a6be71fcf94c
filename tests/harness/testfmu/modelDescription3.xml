<?xml version="1.0" encoding="UTF-8"?>
<!-- Test fixture for the harness (hand-written): the Oscillator of modelDescription.xml as an
     FMI 3.0 FMU, the same variables in the same order. The value references are the
     binary's, which counts them per type as FMI 2.0 does; FMI 3.0 wants them unique over all
     types, which fmurun does not require (it groups them by type, as for 2.0). FMI 3.0 has
     no input derivatives, so inputs are held over a step. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Oscillator"
  instantiationToken="{5c8a3f0e-8f0d-4d3e-9a57-harness-oscillator-1}"
  description="Linear oscillator with a closed-form step, for the fmurun tests"
  generationTool="hand-written"
  variableNamingConvention="flat">
  <CoSimulation
    modelIdentifier="@MODEL_IDENTIFIER@"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"
    providesDirectionalDerivatives="false"
    hasEventMode="false"/>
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
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01" tolerance="1e-6"/>
  <ModelVariables>
    <Float64 name="x" valueReference="0" causality="output" variability="continuous" initial="exact" unit="m" start="1"/>
    <Float64 name="v" valueReference="1" causality="output" variability="continuous" initial="exact" unit="m/s" start="0"/>
    <Float64 name="F" valueReference="2" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="w0" valueReference="3" causality="parameter" variability="fixed" unit="rad/s" start="2"/>
    <Float64 name="m" valueReference="4" causality="parameter" variability="fixed" unit="kg" start="1"/>
    <Float64 name="zeta" valueReference="5" causality="parameter" variability="fixed" description="damping ratio, used when damped is true" start="0.1"/>
    <Float64 name="angle" valueReference="6" causality="parameter" variability="fixed" declaredType="Angle" start="0"/>
    <Float64 name="speed" valueReference="7" causality="parameter" variability="fixed" unit="1/s" displayUnit="rpm" start="0"/>
    <Float64 name="discard_at" valueReference="8" causality="parameter" variability="fixed" description="DoStep returns fmi3Discard when time passes this (negative: never)" unit="s" start="-1"/>
    <Float64 name="angle_out" valueReference="9" causality="output" variability="discrete" declaredType="Angle"/>
    <Float64 name="speed_out" valueReference="10" causality="output" variability="discrete" unit="1/s" displayUnit="rpm"/>
    <Float64 name="F_out" valueReference="11" causality="output" variability="continuous" unit="N"/>
    <Float64 name="time_out" valueReference="12" causality="output" variability="continuous" unit="s"/>
    <Float64 name="resource_value" valueReference="13" causality="output" variability="discrete" description="the number in resources/value.txt"/>
    <Float64 name="temp" valueReference="14" causality="parameter" variability="fixed" unit="K" displayUnit="degC" start="300"/>
    <Float64 name="temp_out" valueReference="15" causality="output" variability="discrete" unit="K" displayUnit="degC"/>
    <Int32 name="count" valueReference="0" causality="input" variability="discrete" start="0"/>
    <Int32 name="count_out" valueReference="1" causality="output" variability="discrete"/>
    <Int32 name="steps" valueReference="2" causality="output" variability="discrete" description="fmi3DoStep calls so far"/>
    <Boolean name="damped" valueReference="0" causality="parameter" variability="fixed" start="false"/>
    <Boolean name="damped_out" valueReference="1" causality="output" variability="discrete"/>
    <String name="label" valueReference="0" causality="parameter" variability="fixed"><Start value="osc"/></String>
    <String name="label_out" valueReference="1" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0"/>
    <Output valueReference="1"/>
    <Output valueReference="9"/>
    <Output valueReference="10"/>
    <Output valueReference="11" dependencies="2"/>
    <Output valueReference="12"/>
    <Output valueReference="13"/>
    <Output valueReference="15"/>
  </ModelStructure>
</fmiModelDescription>
