<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="InputEvent3" instantiationToken="{tests-inputevent3}">
  <ModelExchange modelIdentifier="InputEvent3"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="999" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="0" causality="output" variability="continuous" initial="exact" start="0"/>
    <Float64 name="der(x)" valueReference="1" causality="local" variability="continuous" derivative="0"/>
    <Int32 name="n" valueReference="6000" causality="input" variability="discrete" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/>
    <ContinuousStateDerivative valueReference="1" dependencies="6000"/>
    <InitialUnknown valueReference="1" dependencies="6000"/>
  </ModelStructure>
</fmiModelDescription>
