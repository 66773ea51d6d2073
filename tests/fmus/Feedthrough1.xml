<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="Feedthrough1" modelIdentifier="Feedthrough1" guid="{tests-feedthrough1}" numberOfContinuousStates="0" numberOfEventIndicators="0">
  <TypeDefinitions>
    <Type name="Option"><EnumerationType><Item name="first"/><Item name="second"/><Item name="third"/></EnumerationType></Type>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2"/>
  <ModelVariables>
    <ScalarVariable name="real_in" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="real_out" valueReference="1" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="real_param" valueReference="2" causality="internal" variability="parameter"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="int_in" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="int_out" valueReference="1" causality="output" variability="discrete"><Integer/><DirectDependency><Name>int_in</Name></DirectDependency></ScalarVariable>
    <ScalarVariable name="enum_in" valueReference="2" causality="input" variability="discrete"><Enumeration declaredType="Option" start="1"/></ScalarVariable>
    <ScalarVariable name="enum_out" valueReference="3" causality="output" variability="discrete"><Enumeration declaredType="Option"/><DirectDependency><Name>enum_in</Name></DirectDependency></ScalarVariable>
    <ScalarVariable name="int_param" valueReference="4" causality="internal" variability="parameter"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="bool_in" valueReference="0" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="bool_out" valueReference="1" causality="output" variability="discrete"><Boolean/><DirectDependency/></ScalarVariable>
    <ScalarVariable name="bool_param" valueReference="2" causality="internal" variability="parameter"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="string_in" valueReference="0" causality="input" variability="discrete"><String start=""/></ScalarVariable>
    <ScalarVariable name="string_out" valueReference="1" causality="output" variability="discrete"><String/><DirectDependency><Name>string_in</Name></DirectDependency></ScalarVariable>
    <ScalarVariable name="string_param" valueReference="2" causality="internal" variability="parameter"><String start="Set me!"/></ScalarVariable>
  </ModelVariables>
  <Implementation>
    <CoSimulation_StandAlone>
      <Capabilities canHandleVariableCommunicationStepSize="true"/>
    </CoSimulation_StandAlone>
  </Implementation>
</fmiModelDescription>
