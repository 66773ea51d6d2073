<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="StateSpace3" instantiationToken="{tests-statespace3}">
  <CoSimulation modelIdentifier="StateSpace3" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="999" causality="independent" variability="continuous"/>
    <UInt64 name="n" valueReference="9000" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="A" valueReference="0" causality="parameter" variability="fixed" start="-1 0 0 0 -1 0 0 0 -1">
      <Dimension valueReference="9000"/><Dimension valueReference="9000"/>
    </Float64>
    <Float64 name="B" valueReference="64" causality="parameter" variability="fixed" start="1 0 0 0 1 0 0 0 1">
      <Dimension valueReference="9000"/><Dimension valueReference="9000"/>
    </Float64>
    <Float64 name="u" valueReference="128" causality="input" variability="continuous" start="0 0 0">
      <Dimension valueReference="9000"/>
    </Float64>
    <Float64 name="y" valueReference="136" causality="output" variability="continuous">
      <Dimension valueReference="9000"/>
    </Float64>
    <Float64 name="x0" valueReference="144" causality="parameter" variability="fixed" start="1 1 1">
      <Dimension valueReference="9000"/>
    </Float64>
    <Float64 name="stop_at" valueReference="160" causality="parameter" variability="fixed" start="-1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="136" dependencies=""/>
    <InitialUnknown valueReference="136" dependencies="144"/>
  </ModelStructure>
</fmiModelDescription>
