<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Feedthrough3" instantiationToken="{tests-feedthrough3}">
  <CoSimulation modelIdentifier="Feedthrough3" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <EnumerationType name="Option"><Item name="first" value="1"/><Item name="second" value="2"/><Item name="third" value="3"/></EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="999" causality="independent" variability="continuous"/>
    <Float64 name="float64_in" valueReference="0" causality="input" variability="continuous" start="0"/>
    <Float64 name="float64_out" valueReference="1" causality="output" variability="continuous"/>
    <Float32 name="float32_in" valueReference="1000" causality="input" variability="continuous" start="0"/>
    <Float32 name="float32_out" valueReference="1001" causality="output" variability="continuous"/>
    <Int8 name="int8_in" valueReference="2000" causality="input" variability="discrete" start="0"/>
    <Int8 name="int8_out" valueReference="2001" causality="output" variability="discrete"/>
    <UInt8 name="uint8_in" valueReference="3000" causality="input" variability="discrete" start="0"/>
    <UInt8 name="uint8_out" valueReference="3001" causality="output" variability="discrete"/>
    <Int16 name="int16_in" valueReference="4000" causality="input" variability="discrete" start="0"/>
    <Int16 name="int16_out" valueReference="4001" causality="output" variability="discrete"/>
    <UInt16 name="uint16_in" valueReference="5000" causality="input" variability="discrete" start="0"/>
    <UInt16 name="uint16_out" valueReference="5001" causality="output" variability="discrete"/>
    <Int32 name="int32_in" valueReference="6000" causality="input" variability="discrete" start="0"/>
    <Int32 name="int32_out" valueReference="6001" causality="output" variability="discrete"/>
    <UInt32 name="uint32_in" valueReference="7000" causality="input" variability="discrete" start="0"/>
    <UInt32 name="uint32_out" valueReference="7001" causality="output" variability="discrete"/>
    <Int64 name="int64_in" valueReference="8000" causality="input" variability="discrete" start="0"/>
    <Int64 name="int64_out" valueReference="8001" causality="output" variability="discrete"/>
    <UInt64 name="uint64_in" valueReference="9000" causality="input" variability="discrete" start="0"/>
    <UInt64 name="uint64_out" valueReference="9001" causality="output" variability="discrete"/>
    <Boolean name="boolean_in" valueReference="10000" causality="input" variability="discrete" start="false"/>
    <Boolean name="boolean_out" valueReference="10001" causality="output" variability="discrete"/>
    <String name="string_in" valueReference="11000" causality="input" variability="discrete"><Start value=""/></String>
    <String name="string_out" valueReference="11001" causality="output" variability="discrete"/>
    <Binary name="binary_in" valueReference="12000" causality="input" variability="discrete"><Start value=""/></Binary>
    <Binary name="binary_out" valueReference="12001" causality="output" variability="discrete"/>
    <Float64 name="stop_at" valueReference="2" causality="parameter" variability="fixed" start="1e300"/>
    <Float64 name="return_early_at" valueReference="3" causality="parameter" variability="fixed" start="-1"/>
    <Enumeration name="enum_in" declaredType="Option" valueReference="8002" causality="input" variability="discrete" start="1"/>
    <Enumeration name="enum_out" declaredType="Option" valueReference="8003" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="1001" dependencies="1000" dependenciesKind="dependent"/>
    <Output valueReference="2001" dependencies="2000" dependenciesKind="dependent"/>
    <Output valueReference="3001" dependencies="3000" dependenciesKind="dependent"/>
    <Output valueReference="4001" dependencies="4000" dependenciesKind="dependent"/>
    <Output valueReference="5001" dependencies="5000" dependenciesKind="dependent"/>
    <Output valueReference="6001" dependencies="6000" dependenciesKind="dependent"/>
    <Output valueReference="7001" dependencies="7000" dependenciesKind="dependent"/>
    <Output valueReference="8001" dependencies="8000" dependenciesKind="dependent"/>
    <Output valueReference="9001" dependencies="9000" dependenciesKind="dependent"/>
    <Output valueReference="10001" dependencies="10000" dependenciesKind="dependent"/>
    <Output valueReference="11001" dependencies="11000" dependenciesKind="dependent"/>
    <Output valueReference="12001" dependencies="12000" dependenciesKind="dependent"/>
    <Output valueReference="8003" dependencies="8002" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="1" dependencies="0"/>
    <InitialUnknown valueReference="1001" dependencies="1000"/>
    <InitialUnknown valueReference="2001" dependencies="2000"/>
    <InitialUnknown valueReference="3001" dependencies="3000"/>
    <InitialUnknown valueReference="4001" dependencies="4000"/>
    <InitialUnknown valueReference="5001" dependencies="5000"/>
    <InitialUnknown valueReference="6001" dependencies="6000"/>
    <InitialUnknown valueReference="7001" dependencies="7000"/>
    <InitialUnknown valueReference="8001" dependencies="8000"/>
    <InitialUnknown valueReference="9001" dependencies="9000"/>
    <InitialUnknown valueReference="10001" dependencies="10000"/>
    <InitialUnknown valueReference="11001" dependencies="11000"/>
    <InitialUnknown valueReference="12001" dependencies="12000"/>
    <InitialUnknown valueReference="8003" dependencies="8002"/>
  </ModelStructure>
</fmiModelDescription>
